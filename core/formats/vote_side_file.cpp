#include "core/formats/vote_side_file.h"

#include <algorithm>

#include "core/common/error.h"
#include "core/formats/npz.h"
#include "core/ontology/ontology.h"

namespace wildocc {
namespace fs = std::filesystem;

long VoteSideFile::row_of(uint32_t voxel) const {
  const auto it = std::lower_bound(rows.begin(), rows.end(), voxel);
  return it != rows.end() && *it == voxel ? static_cast<long>(it - rows.begin()) : -1;
}

fs::path vote_side_file_of(const fs::path& grid_file) {
  return grid_file.parent_path() / (grid_file.stem().string() + "_vote.npz");
}

namespace {
std::vector<float> float_column(const std::map<std::string, NpyArray>& arrays, const std::string& name,
                                size_t rows, const fs::path& file) {
  const auto it = arrays.find(name);
  if (it == arrays.end()) throw DataError(file, "no array '" + name + "'");
  const NpyArray& a = it->second;
  if (a.dtype != "<f4" || a.shape.size() != 1)
    throw DataError(file, "'" + name + "' is " + a.dtype + " of shape " + shape_string(a.shape) +
                              ", not <f4 of one dimension");
  if (a.element_count() != rows)
    throw DataError(file, "'" + name + "' has " + std::to_string(a.element_count()) + " values for " +
                              std::to_string(rows) + " voxels of the grid");
  return {a.as<float>(), a.as<float>() + a.element_count()};
}
}  // namespace

VoteSideFile read_vote_side_file(const fs::path& file, const OccupancyGrid& generated) {
  VoteSideFile side;
  for (size_t v = 0; v < generated.size(); ++v)
    if (generated.labels()[v] != kEmpty) side.rows.push_back(static_cast<uint32_t>(v));
  const auto arrays = read_npz(file);
  side.confidence = float_column(arrays, "confidence", side.rows.size(), file);
  side.nearest_distance = float_column(arrays, "nearest_distance", side.rows.size(), file);
  return side;
}

}  // namespace wildocc
