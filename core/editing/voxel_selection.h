#pragma once
// Which voxels a tool acts on, as linear indices (C order). Pure geometry on
// the grid, so every tool is testable without a window.
#include <Eigen/Core>
#include <optional>
#include <vector>

#include "core/grid/grid_spec.h"
#include "core/grid/occupancy_grid.h"
#include "core/grid/voxel_geometry.h"

namespace wildocc {

// Every voxel whose centre lies within `radius` voxels of `center` (ego frame).
std::vector<uint32_t> select_sphere(const GridSpec& spec, const Eigen::Vector3d& center, double radius_voxels);

// Every voxel of the inclusive index box, clamped to the grid.
std::vector<uint32_t> select_box(const GridSpec& spec, VoxelIndex lo, VoxelIndex hi);

// The 6-connected component of `seed`'s class that contains `seed`, spreading
// only through voxels inside `view`'s z-slice and clipping box: a fill does not
// reach shown voxels through hidden ones (the class is the seed's throughout).
std::vector<uint32_t> flood_fill(const OccupancyGrid& grid, const GridSpec& spec, const VoxelIndex& seed,
                                 const VoxelFilter& view = VoxelFilter());

// The voxels of column (i, j): all of them (`whole`), or those from the
// lowest to the highest occupied one (filling the gaps between).
std::vector<uint32_t> select_column(const OccupancyGrid& grid, const GridSpec& spec, int i, int j, bool whole);

// The empty voxel in front of the first shown voxel along a ray: where
// "add a voxel on the surface under the cursor" puts it.
std::optional<VoxelIndex> voxel_before_hit(const OccupancyGrid& grid, const GridSpec& spec, const VoxelFilter& filter,
                                           const Eigen::Vector3d& origin, const Eigen::Vector3d& direction);

// A camera as the view sees it: ego → clip matrix, the viewport in pixels
// (y down, as Qt's), and the eye position for the front-most test.
struct ScreenCamera {
  Eigen::Matrix4d ego_to_clip = Eigen::Matrix4d::Identity();
  int width = 1, height = 1;
  Eigen::Vector3d eye = Eigen::Vector3d::Zero();
  // Pixel position of an ego point; nullopt behind the camera.
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& p) const;
};

bool polygon_contains(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& point);

// Shown occupied voxels whose centre projects inside the screen polygon (a
// rectangle is four corners). `front_only`: only those seen from the eye,
// i.e. the first shown voxel on the ray from the eye to the centre.
std::vector<uint32_t> select_in_polygon(const OccupancyGrid& grid, const GridSpec& spec, const VoxelFilter& filter,
                                        const ScreenCamera& camera, const std::vector<Eigen::Vector2d>& polygon,
                                        bool front_only);

}  // namespace wildocc
