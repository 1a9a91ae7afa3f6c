#pragma once
// A lighter stand-in for a full grid while the camera moves: blocks of
// factor³ voxels merged into one, labelled by the most frequent shown label
// of the block. A half-full 100×100×40 grid has ~600 k exposed faces; its
// factor-2 stand-in has ~10 k (bench_render prints both frame times).
#include "core/grid/grid_spec.h"
#include "core/grid/occupancy_grid.h"
#include "core/grid/voxel_geometry.h"

namespace wildocc {

struct CoarseGrid {
  GridSpec spec;
  OccupancyGrid grid;
};

// Only voxels `filter` shows take part; the result is drawn with a default filter.
CoarseGrid coarsen(const OccupancyGrid& grid, const GridSpec& spec, const VoxelFilter& filter, int factor);

}  // namespace wildocc
