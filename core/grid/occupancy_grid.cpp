#include "core/grid/occupancy_grid.h"

#include <algorithm>

#include "core/common/error.h"
#include "core/ontology/ontology.h"

namespace wildocc {

namespace {
size_t checked_voxel_count(const VoxelIndex& dims) {
  check_grid_dims(dims);
  return static_cast<size_t>(dims[0]) * static_cast<size_t>(dims[1]) * static_cast<size_t>(dims[2]);
}
}  // namespace

OccupancyGrid::OccupancyGrid(VoxelIndex dims) : dims_(dims), labels_(checked_voxel_count(dims), kEmpty) {}

size_t OccupancyGrid::occupied_count() const {
  return static_cast<size_t>(
      std::count_if(labels_.begin(), labels_.end(), [](uint8_t l) { return l != kEmpty && l != kIgnore; }));
}

void OccupancyGrid::set_mask(const std::string& name, std::vector<uint8_t> mask) {
  if (mask.size() != labels_.size())
    throw Error("mask '" + name + "' has " + std::to_string(mask.size()) + " entries for " +
                std::to_string(labels_.size()) + " voxels");
  masks_[name] = std::move(mask);
}

const std::vector<uint8_t>* OccupancyGrid::mask(const std::string& name) const {
  auto it = masks_.find(name);
  return it == masks_.end() ? nullptr : &it->second;
}

}  // namespace wildocc
