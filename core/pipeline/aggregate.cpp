#include "core/pipeline/aggregate.h"

#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <unordered_set>

#include "core/common/error.h"
#include "core/common/progress.h"
#include "core/ontology/ontology.h"
#include "core/rellis/sequence.h"

namespace wildocc {

std::pair<Eigen::Vector3d, Eigen::Vector3d> window_bounds(const Sequence& seq, size_t first, size_t last,
                                                          const GridSpec& grid, double margin) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e18), hi = Eigen::Vector3d::Constant(-1e18);
  const Eigen::Isometry3d ego_to_sensor = grid.sensor_to_ego.inverse();
  for (size_t i = first; i < last; ++i)
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector3d c((corner & 1) ? grid.max().x() : grid.min.x(), (corner & 2) ? grid.max().y() : grid.min.y(),
                              (corner & 4) ? grid.max().z() : grid.min.z());
      const Eigen::Vector3d w = seq.poses()[i] * (ego_to_sensor * c);
      lo = lo.cwiseMin(w);
      hi = hi.cwiseMax(w);
    }
  return {lo - Eigen::Vector3d::Constant(margin), hi + Eigen::Vector3d::Constant(margin)};
}

namespace {

struct Candidate {
  uint64_t cell;  // thinning cell key; ground and non-ground thin separately
  uint32_t order; // arrival order: the first point of a cell is kept
  Eigen::Vector3f point;
  uint16_t label;
  float intensity;
  uint32_t scan;
  uint32_t in_scan;  // index among the scan's returns
  bool ground;
};

// Ground and non-ground thin separately: the ground bit keeps their cells apart.
// Size 0 is no thinning: every point its own key (its scan and index), which
// no cell of its group can share since the whole group is unthinned. (A 0 used
// to divide by zero and send a whole window's non-ground into one cell.)
uint64_t cell_key(const Eigen::Vector3f& p, double size, bool ground, uint32_t scan, uint32_t point) {
  const uint64_t group = static_cast<uint64_t>(ground) << 63;
  if (size == 0) return group | (static_cast<uint64_t>(scan) << 24) | point;
  return group | thinning_cell(p, size);
}

}  // namespace

uint64_t thinning_cell(const Eigen::Vector3f& p, double size) {
  const auto q = [&](float v) { return static_cast<uint64_t>(static_cast<int64_t>(std::floor(v / size)) + (1 << 20)) & 0x1FFFFF; };
  return (q(p.x()) << 42) | (q(p.y()) << 21) | q(p.z());
}

AggregatedCloud aggregate_window(const Sequence& seq, size_t first, size_t last, const GtConfig& config,
                                 Progress& progress) {
  if (first >= last || last > seq.size())
    throw DataError(seq.root(), "empty window [" + std::to_string(first) + ", " + std::to_string(last) + ")");
  const Ontology& ontology = seq.ontology();
  const auto ground_ids = config.ground_raw_ids(ontology);
  const bool drop_unlabelled = config.unlabelled_points == "drop";
  const auto [lo, hi] = window_bounds(seq, first, last, config.grid, config.crop_margin);
  const Eigen::Vector3f lo_f = lo.cast<float>(), hi_f = hi.cast<float>();

  AggregatedCloud cloud;
  cloud.first_scan = first;
  cloud.last_scan = last;
  std::vector<std::vector<Candidate>> per_scan(last - first);
  std::vector<size_t> raw(last - first, 0), unlabelled(last - first, 0);
  progress.begin("aggregate", last - first);
  std::atomic<size_t> done{0};
  std::mutex progress_mutex;
  const Eigen::Isometry3f sensor_to_ego = config.grid.sensor_to_ego.cast<float>();
  tbb::parallel_for(first, last, [&](size_t i) {
    if (progress.cancelled() || config.held_out(i - first)) return;
    const Scan scan = seq.load_scan(i);
    const Eigen::Isometry3f pose = seq.poses()[i].cast<float>();
    auto& out = per_scan[i - first];
    raw[i - first] = scan.points.size();
    out.reserve(scan.points.size());
    // A scan's later point in a cell its earlier point holds is never the
    // window's first there: dropping it now leaves the thinning below as it
    // was and sorts fewer points.
    std::unordered_set<uint64_t> cells_of_scan;
    cells_of_scan.reserve(scan.points.size());
    for (size_t p = 0; p < scan.points.size(); ++p) {
      const auto& q = scan.points[p];
      // The robot itself: the self box is in the ego frame (SPEC), not the sensor's (the same while
      // sensor_to_ego has no translation, as by default).
      const Eigen::Vector3f e = sensor_to_ego * Eigen::Vector3f(q.x, q.y, q.z);
      if (std::abs(e.x()) <= config.self_box[0] && std::abs(e.y()) <= config.self_box[1] &&
          std::abs(e.z()) <= config.self_box[2])
        continue;
      const uint16_t label = scan.labelled ? scan.labels[p] : 0;
      const RawClass* cls = ontology.find_raw(label);
      if (cls && cls->dynamic) continue;  // moving things smear across a window
      const Eigen::Vector3f w = pose * Eigen::Vector3f(q.x, q.y, q.z);
      if ((w.array() < lo_f.array()).any() || (w.array() > hi_f.array()).any()) continue;
      if (ontology.to_occupancy(label) == kIgnore) {
        ++unlabelled[i - first];
        if (drop_unlabelled) continue;
      }
      const bool ground = std::find(ground_ids.begin(), ground_ids.end(), label) != ground_ids.end();
      const double thin = ground ? config.thin_ground : config.thin_non_ground;
      const uint64_t cell = cell_key(w, thin, ground, static_cast<uint32_t>(i), static_cast<uint32_t>(p));
      if (!cells_of_scan.insert(cell).second) continue;
      out.push_back({cell, 0, w, label, q.intensity, static_cast<uint32_t>(i), static_cast<uint32_t>(p), ground});
    }
    std::lock_guard lock(progress_mutex);
    progress.advance(++done);
  });
  progress.end();
  progress.check_cancelled();

  std::vector<Candidate> all;
  size_t total = 0;
  for (const auto& v : per_scan) total += v.size();
  all.reserve(total);
  for (auto& v : per_scan) {
    for (auto& c : v) {
      c.order = static_cast<uint32_t>(all.size());
      all.push_back(c);
    }
    std::vector<Candidate>().swap(v);
  }
  for (size_t r : raw) cloud.raw_points += r;
  for (size_t u : unlabelled) cloud.unlabelled_points += u;
  if (all.empty()) throw DataError(seq.root(), "no point of scans " + std::to_string(first) + "–" + std::to_string(last - 1) +
                                                   " falls inside their grids: check the grid and the poses");
  // Thinning: one point per cell, the first seen (deterministic).
  tbb::parallel_sort(all.begin(), all.end(),
                     [](const Candidate& a, const Candidate& b) { return a.cell != b.cell ? a.cell < b.cell : a.order < b.order; });
  auto end = std::unique(all.begin(), all.end(), [](const Candidate& a, const Candidate& b) { return a.cell == b.cell; });
  all.erase(end, all.end());
  std::sort(all.begin(), all.end(), [](const Candidate& a, const Candidate& b) { return a.order < b.order; });
  cloud.points.reserve(all.size());
  for (const auto& c : all) {
    cloud.points.push_back(c.point);
    cloud.labels.push_back(c.label);
    cloud.intensity.push_back(c.intensity);
    cloud.scan.push_back(c.scan);
    cloud.point_in_scan.push_back(c.in_scan);
    cloud.ground.push_back(c.ground);
  }
  for (size_t i = first; i < last; ++i) cloud.sensor_origin_of_scan.push_back(seq.poses()[i].translation().cast<float>());
  return cloud;
}

}  // namespace wildocc
