#include "core/pipeline/lidar_masks.h"

#include <pthread.h>
#include <sched.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <cmath>
#include <mutex>

#include "core/common/progress.h"
#include "core/rellis/layout.h"
#include "core/rellis/scan.h"
#include "core/rellis/sequence.h"

namespace wildocc {
namespace fs = std::filesystem;

fs::path masks_path(const fs::path& out, uint32_t frame) { return out / (layout::frame_name(frame) + "_masks.npz"); }

bool in_self_box(const Eigen::Vector3f& sensor_point, const GtConfig& c) {
  // In float, as aggregate_window tests it, so a return on the box's surface
  // is dropped or kept by both alike.
  const Eigen::Vector3f e = c.grid.sensor_to_ego.cast<float>() * sensor_point;
  return std::abs(e.x()) <= c.self_box[0] && std::abs(e.y()) <= c.self_box[1] && std::abs(e.z()) <= c.self_box[2];
}

void append_scan_rays(const Scan& scan, const Eigen::Isometry3d& world_from_sensor, const GtConfig& c,
                      std::vector<LidarRay>& rays) {
  const Eigen::Isometry3f pose = world_from_sensor.cast<float>();
  const Eigen::Vector3f origin = pose.translation();
  for (const LidarPoint& q : scan.points) {
    const Eigen::Vector3f p(q.x, q.y, q.z);
    if (!in_self_box(p, c)) rays.push_back({origin, pose * p});
  }
}

std::vector<LidarRay> window_rays(const Sequence& seq, size_t first, size_t last, const GtConfig& c) {
  std::vector<LidarRay> rays;
  for (size_t i = first; i < last; ++i) append_scan_rays(read_scan(seq.scan_path(i), std::nullopt), seq.poses()[i], c, rays);
  return rays;
}

Eigen::Isometry3d world_from_ego(const Sequence& seq, size_t scan, const GridSpec& grid) {
  return seq.poses()[scan] * grid.sensor_to_ego.inverse();
}

std::unique_ptr<WorldVisibility> window_visibility(const Sequence& seq, size_t first, size_t last,
                                                   const std::vector<size_t>& grid_scans, const GtConfig& c,
                                                   Progress& progress) {
  return VisibilityAhead(seq, first, last, grid_scans, c, progress, /*start_thread=*/false).finish();
}

namespace {
bool make_this_thread_idle_class() {
  sched_param none{};
  return pthread_setschedparam(pthread_self(), SCHED_IDLE, &none) == 0;
}
}  // namespace

VisibilityAhead::VisibilityAhead(const Sequence& seq, size_t first, size_t last, const std::vector<size_t>& grid_scans,
                                 const GtConfig& c, Progress& progress, bool start_thread)
    : sequence_(seq), config_(c), progress_(progress), first_(first), last_(last), next_(first) {
  std::vector<Eigen::Isometry3d> grids;
  grids.reserve(grid_scans.size());
  for (size_t i : grid_scans) grids.push_back(world_from_ego(seq, i, c.grid));
  visibility_ = std::make_unique<WorldVisibility>(c.grid, grids, kMaskCellPerVoxel * c.grid.voxel_size);
  const size_t cores = tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism);
  if (!start_thread || cores < 2) return;
  // One a core: the window's 400 scans all traversed before the solves end,
  // where one thread had reached 358-362 (docs/ground-truth-pipeline.md).
  for (size_t n = 0; n < cores; ++n)
    threads_.emplace_back([this] {
      if (!make_this_thread_idle_class()) return;  // at normal priority it would slow the solves (3x, measured)
      try {
        while (!stop_ && !progress_.cancelled() && traverse_next()) {
        }
      } catch (...) {
        const std::lock_guard lock(failed_mutex_);
        if (!failed_) failed_ = std::current_exception();
      }
    });
}

VisibilityAhead::~VisibilityAhead() { stop_threads(); }

void VisibilityAhead::stop_threads() {
  stop_ = true;
  for (std::thread& thread : threads_)
    if (thread.joinable()) thread.join();
}

bool VisibilityAhead::traverse_next() {
  const size_t i = next_++;
  if (i >= last_) return false;
  if (!traverse_scan(i, /*interruptible=*/true)) {
    const std::lock_guard lock(abandoned_mutex_);
    abandoned_.push_back(i);
    return false;
  }
  return true;
}

bool VisibilityAhead::traverse_scan(size_t i, bool interruptible) {
  std::vector<LidarRay> rays;
  append_scan_rays(read_scan(sequence_.scan_path(i), std::nullopt), sequence_.poses()[i], config_, rays);
  for (size_t r = 0; r < rays.size(); ++r) {
    if (interruptible && r % kRaysBetweenStopChecks == 0 && stop_) return false;
    visibility_->add(rays[r]);
  }
  ++done_;
  return true;
}

std::unique_ptr<WorldVisibility> VisibilityAhead::finish() {
  // The threads stop within kRaysBetweenStopChecks rays, leaving the scan they
  // held to the list: at the idle class, a whole scan could wait long for a
  // core another process keeps busy (seen: test_masks under ASan beside a
  // build, over 300 s in the join). The cells are a union, so rays of an
  // abandoned scan traversed twice change nothing.
  stop_threads();
  done_ahead_ = done_;
  std::vector<size_t> rest = abandoned_;
  for (size_t i = next_.exchange(last_); i < last_; ++i) rest.push_back(i);
  progress_.begin("masks " + std::to_string(first_) + "-" + std::to_string(last_ - 1), last_ - first_);
  std::mutex progress_mutex;
  tbb::parallel_for(size_t{0}, rest.size(), [&](size_t n) {
    if (progress_.cancelled()) return;
    traverse_scan(rest[n], /*interruptible=*/false);
    const std::lock_guard lock(progress_mutex);
    progress_.advance(done_);
  });
  progress_.end();
  if (failed_) std::rethrow_exception(failed_);
  progress_.check_cancelled();
  visibility_->finish();
  return std::move(visibility_);
}

}  // namespace wildocc
