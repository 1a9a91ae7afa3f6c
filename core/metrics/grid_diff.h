#pragma once
// Voxel-by-voxel difference of two grids, for the studio's compare view:
// same class, missing (occupied in the reference only), extra (in the other
// only), other class (both occupied, classes differ).
#include <array>
#include <cstdint>

#include "core/grid/occupancy_grid.h"

namespace wildocc {

enum DiffKind : uint8_t { kDiffNone = 0, kDiffSame = 1, kDiffMissing = 2, kDiffExtra = 3, kDiffOtherClass = 4 };

struct DiffCounts {
  std::array<size_t, 5> count{};
};

// Ignored voxels (255) of the reference count as no difference. Throws Error
// for grids of different sizes.
OccupancyGrid diff_grids(const OccupancyGrid& reference, const OccupancyGrid& other, DiffCounts* counts = nullptr);

}  // namespace wildocc
