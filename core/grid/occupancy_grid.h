#pragma once
// A dense semantic occupancy grid: one occupancy id per voxel (0 empty,
// 1..8 classes, 255 ignore), C order over (x, y, z), plus optional named
// per-voxel masks (e.g. "mask_lidar", "mask_camera", "invalid", "occluded").
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/grid/grid_spec.h"

namespace wildocc {

class OccupancyGrid {
 public:
  OccupancyGrid() = default;
  explicit OccupancyGrid(VoxelIndex dims);

  const VoxelIndex& dims() const { return dims_; }
  size_t size() const { return labels_.size(); }
  size_t index(int i, int j, int k) const {
    return (static_cast<size_t>(i) * static_cast<size_t>(dims_[1]) + static_cast<size_t>(j)) *
               static_cast<size_t>(dims_[2]) + static_cast<size_t>(k);
  }
  bool contains(long i, long j, long k) const {
    return i >= 0 && j >= 0 && k >= 0 && i < dims_[0] && j < dims_[1] && k < dims_[2];
  }
  uint8_t at(int i, int j, int k) const { return labels_[index(i, j, k)]; }
  void set(int i, int j, int k, uint8_t label) { labels_[index(i, j, k)] = label; }

  std::vector<uint8_t>& labels() { return labels_; }
  const std::vector<uint8_t>& labels() const { return labels_; }
  // Voxels neither empty nor ignored.
  size_t occupied_count() const;

  // Masks have one byte (0/1) per voxel; set_mask checks the size.
  void set_mask(const std::string& name, std::vector<uint8_t> mask);
  const std::map<std::string, std::vector<uint8_t>>& masks() const { return masks_; }
  const std::vector<uint8_t>* mask(const std::string& name) const;

  bool operator==(const OccupancyGrid& other) const = default;

 private:
  VoxelIndex dims_{0, 0, 0};
  std::vector<uint8_t> labels_;
  std::map<std::string, std::vector<uint8_t>> masks_;
};

}  // namespace wildocc
