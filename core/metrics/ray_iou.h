#pragma once
// RayIoU (SparseOcc, arXiv 2312.17118; the CVPR 2024 occupancy challenge's
// metric), as its evaluation code computes it, adapted to our sensor and grid
// (docs/evaluation.md, "RayIoU"): query rays are cast from LiDAR origins of
// the scan and of its neighbours through the truth and the prediction; each
// stops at its first occupied voxel, which gives a class and a depth. A ray
// counts for class c when both hit c at depths less than a threshold apart
// (1, 2 and 4 m). Per class and threshold IoU = agree / (truth + predicted −
// agree) over the rays the truth stops; RayIoU is the mean over the classes
// (a NaN-mean, as mIoU) and the thresholds.
//
// Voxel mIoU rewards a surface predicted thick (its extra voxels sit where
// the truth's rays never reach); a ray sees only the first voxel it meets, so
// a surface predicted in front of the truth's costs depth.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "core/grid/grid_spec.h"

namespace wildocc {

class OccupancyGrid;
class Sequence;

inline constexpr std::array<double, 3> kRayIouThresholds{1.0, 2.0, 4.0};
// SparseOcc keeps at most 8 origins a frame, evenly chosen among those that
// lie inside its grid with a margin of 1 m; neighbours are looked for among
// the scans within ±kRayIouNeighbourScans (10 s at 10 Hz; SparseOcc takes a
// 20 s nuScenes scene at 2 Hz).
inline constexpr size_t kRayIouMaxOrigins = 8;
inline constexpr double kRayIouOriginMargin = 1.0;
inline constexpr size_t kRayIouNeighbourScans = 100;

// The query directions, unit vectors in the ego frame: SparseOcc's pitches
// −(π/2 − atan(k + 1)) for k = 0…9 (a ray that meets flat ground at (k + 1)
// sensor heights), continued by the last step up to the OS1-64's upper edge
// (+16.6°, where SparseOcc stops at nuScenes' +12.1°), × azimuth every 1°
// over 360°: 46 × 360 = 16,560 rays an origin.
std::vector<Eigen::Vector3f> rayiou_directions();

// The scan's own sensor origin in its grid's ego frame.
Eigen::Vector3d own_sensor_origin(const GridSpec& grid);
// Origins for the scan at sequence index `scan`, in its ego frame: the sensor
// origins of the scans within ±kRayIouNeighbourScans (its own included) that
// lie in the grid's xy footprint shrunk by kRayIouOriginMargin, at most
// kRayIouMaxOrigins of them, evenly spread (SparseOcc's round(linspace)), in
// scan order.
std::vector<Eigen::Vector3d> rayiou_origins(const Sequence& sequence, size_t scan, const GridSpec& grid);

// Sums over scans: integers, so the same whatever order scans are added in.
class RayIouCounts {
 public:
  // Casts every direction from every origin (ego frame) through both grids.
  // A ray whose first non-empty truth voxel is 255 (ignore), or that leaves
  // the grid without meeting one, is not scored; a predicted 255 is empty,
  // as in the voxel metrics.
  void add(const OccupancyGrid& truth, const OccupancyGrid& prediction, const GridSpec& grid,
           const std::vector<Eigen::Vector3d>& origins, const std::vector<Eigen::Vector3f>& directions);
  // One ray's outcome: the truth's class (not empty or ignore) and depth, the
  // prediction's (kEmpty: nothing hit).
  void add_ray(uint8_t truth, double truth_depth, uint8_t prediction, double prediction_depth);
  void merge(const RayIouCounts& other);

  uint64_t rays() const { return rays_; }
  // NaN when no ray of the truth or the prediction stops at the class.
  double class_iou(size_t threshold, uint8_t cls) const;
  double rayiou(size_t threshold, const std::vector<uint8_t>& classes) const;  // NaN-mean over classes
  double rayiou(const std::vector<uint8_t>& classes) const;                    // over thresholds and classes
  uint64_t truth_rays(uint8_t cls) const { return truth_[cls]; }
  uint64_t predicted_rays(uint8_t cls) const { return predicted_[cls]; }

 private:
  std::array<uint64_t, 256> truth_{}, predicted_{};
  std::array<std::array<uint64_t, 256>, kRayIouThresholds.size()> agree_{};
  uint64_t rays_ = 0;
};

}  // namespace wildocc
