#pragma once
// Moving a grid's voxels into another grid of the same voxel size whose
// voxels coincide with it (e.g. the published WildOcc v1 grid, indexed in the
// raw os1 frame, and the paper's ego grid: i_ego = 99 − i_v1, j_ego = 99 − j_v1).
#include "core/grid/grid_spec.h"
#include "core/grid/occupancy_grid.h"

namespace wildocc {

struct RemapResult {
  OccupancyGrid grid;
  size_t occupied_outside = 0;  // non-empty voxels of the source with no voxel in the target
};

// Each voxel's centre goes through the sensor frame into `to`; masks move
// with the labels (0 where the source has no voxel). Throws Error when the
// grids are not aligned (other voxel size, or centres that do not land on
// centres), since any resampling there would lose or invent voxels.
RemapResult remap_grid(const OccupancyGrid& grid, const GridSpec& from, const GridSpec& to);

// True when every voxel centre of `a` lands on a voxel centre of `b`.
bool grids_aligned(const GridSpec& a, const GridSpec& b);

}  // namespace wildocc
