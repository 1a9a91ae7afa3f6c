#include "core/pipeline/lidar_masks.h"

#include <pthread.h>
#include <sched.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <chrono>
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
  grids_.reserve(grid_scans.size());
  for (size_t i : grid_scans) grids_.push_back(world_from_ego(seq, i, c.grid));
  visibility_ = std::make_unique<WorldVisibility>(c.grid, grids_, kMaskCellPerVoxel * c.grid.voxel_size);
  masks_ahead_.resize(grids_.size());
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
        carry_over_ahead();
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
  std::vector<LidarRay> rays;
  append_scan_rays(read_scan(sequence_.scan_path(i), std::nullopt), sequence_.poses()[i], config_, rays);
  for (const LidarRay& ray : rays) visibility_->add(ray);
  ++done_;
  return true;
}

void VisibilityAhead::finish_visibility() {
  std::call_once(finished_, [this] { visibility_->finish(); });
}

// On a thread of the idle class, in an arena of one: WorldVisibility's own
// parallel loops would otherwise hand their work to TBB's workers, which run
// at normal priority beside the solves.
void VisibilityAhead::carry_over_ahead() {
  const size_t scans = last_ - first_;
  // Another thread may still hold the last scans; finish() does the rest.
  for (;;) {
    if (stop_ || progress_.cancelled()) return;
    if (done_ >= scans) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  tbb::task_arena alone(1);
  alone.execute([this] { finish_visibility(); });
  for (size_t n = next_grid_++; n < grids_.size() && !stop_ && !progress_.cancelled(); n = next_grid_++) {
    const std::vector<uint8_t> mask =
        alone.execute([&] { return visibility_->mask(config_.grid, grids_[n], kMaskSamplesPerAxis); });
    std::vector<uint64_t> bits((mask.size() + 63) / 64, 0);
    for (size_t v = 0; v < mask.size(); ++v) bits[v / 64] |= uint64_t{mask[v] != 0} << (v % 64);
    masks_ahead_[n] = std::move(bits);
    ++masks_done_;
  }
}

std::vector<uint8_t> VisibilityAhead::take_mask(size_t n) {
  if (n >= masks_ahead_.size() || masks_ahead_[n].empty()) return {};
  std::vector<uint8_t> mask(config_.grid.voxel_count());
  const std::vector<uint64_t> bits = std::move(masks_ahead_[n]);
  masks_ahead_[n] = {};
  for (size_t v = 0; v < mask.size(); ++v) mask[v] = static_cast<uint8_t>((bits[v / 64] >> (v % 64)) & 1);
  return mask;
}

std::unique_ptr<WorldVisibility> VisibilityAhead::finish() {
  done_ahead_ = done_;
  // The threads stop after the scans they hold; the rest go to every core.
  stop_ = true;
  progress_.begin("masks " + std::to_string(first_) + "-" + std::to_string(last_ - 1), last_ - first_);
  std::mutex progress_mutex;
  tbb::parallel_for(first_, last_, [&](size_t) {
    if (progress_.cancelled() || !traverse_next()) return;
    const std::lock_guard lock(progress_mutex);
    progress_.advance(done_);
  });
  stop_threads();
  progress_.end();
  if (failed_) std::rethrow_exception(failed_);
  progress_.check_cancelled();
  finish_visibility();
  return std::move(visibility_);
}

}  // namespace wildocc
