#include "core/pipeline/lidar_masks.h"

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
  std::vector<Eigen::Isometry3d> grids;
  grids.reserve(grid_scans.size());
  for (size_t i : grid_scans) grids.push_back(world_from_ego(seq, i, c.grid));
  auto visibility = std::make_unique<WorldVisibility>(c.grid, grids, kMaskCellPerVoxel * c.grid.voxel_size);
  progress.begin("masks " + std::to_string(first) + "-" + std::to_string(last - 1), last - first);
  std::atomic<size_t> done{0};
  std::mutex progress_mutex;
  tbb::parallel_for(first, last, [&](size_t i) {
    if (progress.cancelled()) return;
    std::vector<LidarRay> rays;
    append_scan_rays(read_scan(seq.scan_path(i), std::nullopt), seq.poses()[i], c, rays);
    for (const LidarRay& ray : rays) visibility->add(ray);
    const std::lock_guard lock(progress_mutex);
    progress.advance(++done);
  });
  progress.end();
  progress.check_cancelled();
  visibility->finish();
  return visibility;
}

}  // namespace wildocc
