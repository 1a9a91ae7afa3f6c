#pragma once
// Geometry of a grid for views and picking, kept in core so it is testable
// without a GPU: the exposed faces of the occupied voxels (one quad per face
// between an occupied voxel and a hidden or empty neighbour), and the first
// visible occupied voxel along a ray (3D DDA, Amanatides & Woo).
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "core/grid/grid_spec.h"
#include "core/grid/occupancy_grid.h"

namespace wildocc {

// Which voxels are drawn: by label (0 empty and 255 ignore never are), a
// z-slice, and a clipping box of voxel indices (inclusive on both ends).
struct VoxelFilter {
  std::array<bool, 256> visible{};
  int k_max = 1 << 30;  // z-slice: voxels with k > k_max are hidden
  VoxelIndex box_min{0, 0, 0};
  VoxelIndex box_max{1 << 30, 1 << 30, 1 << 30};
  VoxelFilter() {
    visible.fill(true);
    visible[0] = visible[255] = false;
  }
  bool in_box(int i, int j, int k) const {
    return i >= box_min[0] && j >= box_min[1] && k >= box_min[2] && i <= box_max[0] && j <= box_max[1] &&
           k <= box_max[2] && k <= k_max;
  }
  bool shows(uint8_t label, int i, int j, int k) const { return visible[label] && in_box(i, j, k); }
  bool clips() const { return box_min != VoxelIndex{0, 0, 0} || box_max[0] < (1 << 30) || box_max[1] < (1 << 30) || box_max[2] < (1 << 30); }
};

struct VoxelFaces {
  std::vector<Eigen::Vector3f> corners;  // 4 per face, counter-clockwise seen from outside (ego frame)
  std::vector<uint8_t> labels;           // one per face
  std::vector<uint32_t> voxels;          // linear index of the voxel each face belongs to
  size_t face_count() const { return labels.size(); }
};

VoxelFaces exposed_faces(const OccupancyGrid& grid, const GridSpec& spec, const VoxelFilter& filter);

struct VoxelHit {
  VoxelIndex voxel;
  double distance;  // along the ray from its origin, metres
};

// `origin` and `direction` in the ego frame; direction need not be unit.
std::optional<VoxelHit> first_voxel_on_ray(const OccupancyGrid& grid, const GridSpec& spec, const VoxelFilter& filter,
                                           const Eigen::Vector3d& origin, const Eigen::Vector3d& direction);

}  // namespace wildocc
