#pragma once
// Which voxels of a grid LiDAR rays passed through or ended in (mask_lidar,
// docs/conventions.md, "Visibility masks"). A window of scans holds tens of
// millions of rays and hundreds of grids, each tilted its own way: traversing
// every ray in every grid costs rays × grids. WorldVisibility traverses each
// ray once, exactly (voxel_traversal.h), in a world-aligned grid of cells
// finer than the voxels, and a scan's grid then takes a voxel as observed when
// the cell holding its centre was traversed (the carry-over). exact_lidar_mask
// traverses the rays in one grid itself: the reference the carry-over is
// measured against (docs/ground-truth-pipeline.md, "Visibility masks").
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/grid/grid_spec.h"

namespace wildocc {

// A ray from a sensor origin to its return.
struct LidarRay {
  Eigen::Vector3f from, to;
};

class WorldVisibility {
 public:
  // Cells of side `cell` (metres) are kept wherever a voxel centre of one of
  // `grids` (a grid placed in the world by each world_from_ego) may fall: in
  // blocks of 8 × 8 × 8 cells that hold such a centre. A ray's cells elsewhere
  // are passed over: no grid asks for them.
  WorldVisibility(const GridSpec& grid, const std::vector<Eigen::Isometry3d>& world_from_ego, double cell);
  ~WorldVisibility();
  WorldVisibility(const WorldVisibility&) = delete;
  WorldVisibility& operator=(const WorldVisibility&) = delete;

  // Marks every cell the segment passes through or ends in (world frame).
  // Safe to call from several threads at once; the cells marked are the same
  // whatever the order (a union). Only before finish(). Returns the cells
  // stepped through in blocks kept and not yet full.
  size_t add(const Eigen::Vector3d& from, const Eigen::Vector3d& to);
  size_t add(const LidarRay& ray) { return add(ray.from.cast<double>(), ray.to.cast<double>()); }
  // After the last add(): sums up each block (none, some or all of its cells
  // traversed) for mask().
  void finish();
  // The carry-over (after finish()): 1 for each voxel of `grid` (placed by
  // world_from_ego) where the cell holding any of samples³ points spread
  // evenly inside it (at (m + ½) / samples of the voxel along each axis; 1:
  // its centre) was traversed; C order (i, j, k) as GridSpec.
  std::vector<uint8_t> mask(const GridSpec& grid, const Eigen::Isometry3d& world_from_ego, int samples) const;

  double cell() const { return cell_; }
  size_t blocks() const { return blocks_; }
  size_t bytes() const;  // memory held
  size_t cells_traversed() const;

 private:
  double cell_;
  Eigen::Vector3d origin_;  // world position of cell (0, 0, 0)'s lower corner
  VoxelIndex cells_{0, 0, 0}, block_dims_{0, 0, 0};
  std::vector<uint32_t> block_table_;  // over block_dims_, C order
  std::vector<uint8_t> block_state_;   // the same: none kept, open, full
  std::vector<uint8_t> neighbourhood_;  // the same, after finish(): 27 blocks all full (1), some traversed (2)
  size_t blocks_ = 0;
  bool finished_ = false;
  std::unique_ptr<uint64_t[]> words_;  // 8 words a block: word z & 7, bit (x & 7) | (y & 7) << 3
};

// Exact per grid: 1 for each voxel of `grid` (placed by world_from_ego) that
// one of the rays (world frame) passes through or ends in.
std::vector<uint8_t> exact_lidar_mask(const std::vector<LidarRay>& rays, const GridSpec& grid,
                                      const Eigen::Isometry3d& world_from_ego);

// Voxels set in both, in either: |a ∧ b| / |a ∨ b| (1 when both are empty).
double mask_iou(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b);

}  // namespace wildocc
