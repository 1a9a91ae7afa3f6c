#include "core/formats/labels_folder.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>

#include "core/common/atomic_file.h"
#include "core/common/error.h"
#include "core/grid/grid_remap.h"
#include "core/ontology/ontology.h"

namespace wildocc {
namespace fs = std::filesystem;

LabelsFolder read_labels_folder(const fs::path& dir) {
  LabelsFolder folder;
  const fs::path file = dir / kLabelsFolderFile;
  if (!fs::exists(file)) return folder;
  folder.grid = GridSpec::from_yaml_file(file);
  try {
    const YAML::Node root = YAML::LoadFile(file.string());
    if (const YAML::Node format = root["format"]) folder.format = parse_format(format.as<std::string>());
  } catch (const YAML::Exception& e) {
    throw DataError(file, std::string("invalid YAML: ") + e.what());
  } catch (const DataError&) {
    throw;
  } catch (const Error& e) {
    throw DataError(file, e.what());
  }
  return folder;
}

namespace {
std::string labels_folder_text(OccupancyFormat format, const GridSpec& grid) {
  const GridSpec recorded = format == OccupancyFormat::WildOccV1 ? GridSpec::preset("wildocc-v1") : grid;
  return "format: " + format_name(format) + "\n" + recorded.to_yaml();
}
}  // namespace

void record_labels_folder(const fs::path& dir, OccupancyFormat format, const GridSpec& grid) {
  write_file_atomically(dir / kLabelsFolderFile, labels_folder_text(format, grid));
}

bool record_labels_folder_unless_same(const fs::path& dir, OccupancyFormat format, const GridSpec& grid) {
  const std::string text = labels_folder_text(format, grid);
  const fs::path file = dir / kLabelsFolderFile;
  std::error_code ec;
  if (fs::is_regular_file(file, ec) && read_file(file) == text) return false;
  write_file_atomically(file, text);
  return true;
}

std::optional<OccupancyFormat> folder_format(const fs::path& dir, const std::optional<OccupancyFormat>& given) {
  if (given) return given;
  return read_labels_folder(dir).format;
}

std::optional<GridSpec> recorded_grid(const fs::path& dir, const std::optional<OccupancyFormat>& given) {
  const LabelsFolder folder = read_labels_folder(dir);
  if (given.value_or(folder.format.value_or(OccupancyFormat::WildOcc)) == OccupancyFormat::WildOccV1) return std::nullopt;
  return folder.grid;
}

void check_requested_grid(const fs::path& dir, const std::optional<OccupancyFormat>& given, const GridSpec& requested,
                          const std::string& flag) {
  const auto recorded = recorded_grid(dir, given);
  if (recorded && !recorded->same_geometry(requested))
    throw DataError(dir / kLabelsFolderFile, "records the grid " + recorded->describe() + ", but " + flag + " names " +
                                                 requested.describe() + ": the files lie on the recorded grid (leave " +
                                                 flag + " out to read them on it)");
}

FolderGridReader::FolderGridReader(const GridSpec& source, const GridSpec& target)
    : source_(source), target_(target), remaps_(!source.same_geometry(target)) {
  if (!remaps_) return;
  if (!grids_aligned(source, target))
    throw Error("the grids " + source.describe() + " and " + target.describe() +
                " do not share voxels (other voxel size or offset): reading one on the other would resample");
  // Which target voxels a source voxel lands on: remap a grid of all ones.
  OccupancyGrid ones(source.dims);
  std::fill(ones.labels().begin(), ones.labels().end(), uint8_t{1});
  const RemapResult covered = remap_grid(ones, source, target);
  for (size_t v = 0; v < covered.grid.size(); ++v)
    if (covered.grid.labels()[v] == kEmpty) uncovered_.push_back(v);
}

OccupancyGrid FolderGridReader::read(const fs::path& file, OccupancyFormat format, const Ontology& ontology,
                                     const OccupancyIoOptions& options) const {
  OccupancyGrid grid = read_occupancy(file, format, source_, ontology, options);
  if (!remaps_) return grid;
  RemapResult moved = remap_grid(grid, source_, target_);
  if (moved.occupied_outside > 0)
    throw DataError(file, std::to_string(moved.occupied_outside) + " occupied voxels of its grid " + source_.describe() +
                              " fall outside the grid " + target_.describe());
  for (size_t v : uncovered_) moved.grid.labels()[v] = kIgnore;
  return std::move(moved.grid);
}

FolderGridReader folder_grid_reader(const fs::path& dir, const std::optional<OccupancyFormat>& given,
                                    const GridSpec& target, const std::string& purpose) {
  const GridSpec source = recorded_grid(dir, given).value_or(target);
  if (!source.same_geometry(target) && !grids_aligned(source, target))
    throw DataError(dir / kLabelsFolderFile, "records the grid " + source.describe() + ", which is not aligned with " +
                                                 purpose + " " + target.describe() +
                                                 " (other voxel size or offset): its voxels cannot be moved into it without resampling");
  return FolderGridReader(source, target);
}

}  // namespace wildocc
