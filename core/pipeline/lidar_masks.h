#pragma once
// `wildocc generate`'s visibility masks (docs/conventions.md, "Visibility
// masks"; docs/formats.md): per scan, OUT/NNNNNN_masks.npz beside NNNNNN.npy
// with a uint8 array mask_lidar shaped like the grid, C order (i, j, k),
// 1 = observed: some LiDAR ray of the scan's window, from its sweep's sensor
// origin to its return, passes through the voxel or ends in it.
//
// The window's rays are traversed once into a world-aligned grid of cells of
// kMaskCellPerVoxel voxels (ray_visibility.h), and each scan's grid takes a
// voxel as observed when its centre's cell was traversed; measured against
// exact traversal in each grid in docs/ground-truth-pipeline.md.
#include <atomic>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "core/grid/ray_visibility.h"
#include "core/pipeline/gt_config.h"

namespace wildocc {

class Sequence;
class Progress;
struct Scan;

// The carry-over: world cells of a quarter voxel, and a voxel observed when
// the cell of any of 4 × 4 × 4 points spread inside it was traversed. Against
// exact traversal in each grid: IoU 0.991 on 80-scan windows, where half-voxel
// cells gave 0.94 (centre alone) to 0.976 (8 points), and quarter-voxel cells
// with 2³ points 0.969, 3³ 0.989 (docs/ground-truth-pipeline.md).
inline constexpr double kMaskCellPerVoxel = 0.25;
inline constexpr int kMaskSamplesPerAxis = 4;
inline constexpr const char* kMaskLidar = "mask_lidar";

std::filesystem::path masks_path(const std::filesystem::path& out, uint32_t frame);

// Whether a return (sensor frame) lies in the robot's self box, which the
// aggregation and the rays leave out (tested in the ego frame, in float).
bool in_self_box(const Eigen::Vector3f& sensor_point, const GtConfig& config);

// The rays of one scan (world frame), appended to `rays`: one per return,
// from the sensor origin (world_from_sensor's translation) to the return,
// less the returns in the self box, exactly as aggregate_window drops them
// (ego frame). Records with no return are not in a Scan. Dynamic classes and
// unlabelled returns are rays too: they saw the space in front of them.
void append_scan_rays(const Scan& scan, const Eigen::Isometry3d& world_from_sensor, const GtConfig& config,
                      std::vector<LidarRay>& rays);
// Every ray of scans [first, last) of the sequence (read from their .bin files).
std::vector<LidarRay> window_rays(const Sequence& sequence, size_t first, size_t last, const GtConfig& config);

// Each scan's grid in the world: its pose · sensor_to_ego⁻¹.
Eigen::Isometry3d world_from_ego(const Sequence& sequence, size_t scan, const GridSpec& grid);

// The rays of scans [first, last) traversed, in parallel, into cells kept for
// the grids of `grid_scans` (sequence indices). Reads the scans' .bin files
// again (the aggregation keeps no rays: it thins and crops).
std::unique_ptr<WorldVisibility> window_visibility(const Sequence& sequence, size_t first, size_t last,
                                                   const std::vector<size_t>& grid_scans, const GtConfig& config,
                                                   Progress& progress);

// The same traversal begun early: made before the window's aggregation, it
// starts threads of Linux's idle scheduling class (SCHED_IDLE: they run only
// on a core nothing else of normal priority wants), one a core of the thread
// budget, which take scans one by one while the aggregation, the normals and
// the Poisson solves' child processes run — those leave cores idle (the last
// solve alone, the parent waiting). finish() stops them within a thousand
// rays and does the scans left (and any a thread left half done) on every
// core. The cells are a union, so the masks are
// the same bytes whoever traversed which scan. Without a second core (a
// thread budget of one) or SCHED_IDLE, no thread is started.
class VisibilityAhead {
 public:
  VisibilityAhead(const Sequence& sequence, size_t first, size_t last, const std::vector<size_t>& grid_scans,
                  const GtConfig& config, Progress& progress, bool start_thread);
  ~VisibilityAhead();  // stops the threads (after their scans) and waits for them
  VisibilityAhead(const VisibilityAhead&) = delete;
  VisibilityAhead& operator=(const VisibilityAhead&) = delete;

  // Every scan traversed (the threads' and the rest, in parallel), then
  // WorldVisibility::finish(); rethrows a failure of the threads'.
  std::unique_ptr<WorldVisibility> finish();
  size_t scans_done_ahead() const { return done_ahead_; }  // by the threads, when finish() began
  size_t scans_done() const { return done_; }
  size_t scans_abandoned() const { return abandoned_.size(); }  // left half done by a stopped thread (after finish())

 private:
  // One scan not yet claimed; false when none is left or when stop_ came
  // first (the scan is then in abandoned_ for finish()).
  bool traverse_next();
  // Scan i's rays; false (and not counted done) when interruptible and stop_
  // was set before its last rays.
  bool traverse_scan(size_t i, bool interruptible);
  void stop_threads();
  static constexpr size_t kRaysBetweenStopChecks = 1024;  // about 1 ms of a thread's traversal

  const Sequence& sequence_;
  const GtConfig& config_;
  Progress& progress_;
  size_t first_, last_;
  std::unique_ptr<WorldVisibility> visibility_;
  std::atomic<size_t> next_{0}, done_{0};
  std::atomic<bool> stop_{false};
  size_t done_ahead_ = 0;
  std::vector<std::thread> threads_;
  std::mutex abandoned_mutex_;
  std::vector<size_t> abandoned_;  // scans a thread left when stopped
  std::mutex failed_mutex_;
  std::exception_ptr failed_;
};

}  // namespace wildocc
