#include "core/metrics/ray_iou.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/common/error.h"
#include "core/grid/occupancy_grid.h"
#include "core/grid/lattice_walk.h"
#include "core/ontology/ontology.h"
#include "core/rellis/sequence.h"

namespace wildocc {

namespace {
// The OS1-64's vertical field reaches 16.6° above the horizon (its 33.2°
// field, centred); SparseOcc continues its pitches to nuScenes' 0.21 rad.
constexpr double kUpperPitch = 16.6 * std::numbers::pi / 180;

// Query rays pass over blocks of kBlock³ voxels where neither grid holds
// anything, walking both grids at once (80 scans, 8.2 M rays walked: 17
// block steps and 6.5 voxel steps a ray at 4³). CPU for RayIoU: 2.3 s at 8³,
// 2.5 s at 4³, 2.9 s at 2³, 5.0 s at 16³; one level of 4³ through both grids
// at once against 4³ and 16³ levels walked through the truth first and the
// prediction only for the rays the truth stops: 2.5 against 3.6 s.
constexpr int kBlock = 8;

// A ray's first voxel that stops it in one grid: its label, and the t (along
// the walked segment) where the ray enters it, which is its depth.
struct Hit {
  bool found = false;
  uint8_t label = kEmpty;
  double t = 0;
};
}  // namespace

std::vector<Eigen::Vector3f> rayiou_directions() {
  std::vector<double> pitches;
  for (int k = 0; k < 10; ++k) pitches.push_back(-(std::numbers::pi / 2 - std::atan(k + 1.0)));
  while (pitches.back() < kUpperPitch) pitches.push_back(pitches.back() + (pitches.back() - pitches[pitches.size() - 2]));
  std::vector<Eigen::Vector3f> directions;
  directions.reserve(pitches.size() * 360);
  for (const double pitch : pitches)
    for (int azimuth = 0; azimuth < 360; ++azimuth) {
      const double a = azimuth * std::numbers::pi / 180;
      directions.emplace_back(static_cast<float>(std::cos(pitch) * std::cos(a)), static_cast<float>(std::cos(pitch) * std::sin(a)),
                              static_cast<float>(std::sin(pitch)));
    }
  return directions;
}

Eigen::Vector3d own_sensor_origin(const GridSpec& grid) { return grid.sensor_to_ego.translation(); }

std::vector<Eigen::Vector3d> rayiou_origins(const Sequence& seq, size_t scan, const GridSpec& grid) {
  if (scan >= seq.size()) throw Error("RayIoU: scan index out of the sequence");
  // The scan's ego frame from the world: (pose · sensor_to_ego⁻¹)⁻¹.
  const Eigen::Isometry3d ego_from_world = (seq.poses()[scan] * grid.sensor_to_ego.inverse()).inverse();
  const Eigen::Vector3d lo = grid.min, hi = grid.max();
  const size_t first = scan > kRayIouNeighbourScans ? scan - kRayIouNeighbourScans : 0;
  const size_t last = std::min(seq.size(), scan + kRayIouNeighbourScans + 1);
  std::vector<Eigen::Vector3d> inside;
  for (size_t n = first; n < last; ++n) {
    const Eigen::Vector3d o = n == scan ? own_sensor_origin(grid) : Eigen::Vector3d(ego_from_world * seq.poses()[n].translation());
    if (n == scan || (o.x() > lo.x() + kRayIouOriginMargin && o.x() < hi.x() - kRayIouOriginMargin &&
                      o.y() > lo.y() + kRayIouOriginMargin && o.y() < hi.y() - kRayIouOriginMargin))
      inside.push_back(o);
  }
  if (inside.size() <= kRayIouMaxOrigins) return inside;
  // Evenly spread, as SparseOcc's round(linspace(0, n − 1, 8)) (numpy
  // rounds half to even, as nearbyint does); like it, the scan's own origin
  // may be left out then.
  std::vector<Eigen::Vector3d> chosen;
  for (size_t m = 0; m < kRayIouMaxOrigins; ++m) {
    const double at = static_cast<double>(m) * static_cast<double>(inside.size() - 1) / (kRayIouMaxOrigins - 1);
    chosen.push_back(inside[static_cast<size_t>(std::nearbyint(at))]);
  }
  return chosen;
}

void RayIouCounts::add_ray(uint8_t truth, double truth_depth, uint8_t prediction, double prediction_depth) {
  ++rays_;
  ++truth_[truth];
  if (prediction == kEmpty) return;
  ++predicted_[prediction];
  if (prediction != truth) return;
  const double gap = std::abs(prediction_depth - truth_depth);
  for (size_t t = 0; t < kRayIouThresholds.size(); ++t)
    if (gap < kRayIouThresholds[t]) ++agree_[t][truth];
}

void RayIouCounts::add(const OccupancyGrid& truth, const OccupancyGrid& prediction, const GridSpec& g,
                       const std::vector<Eigen::Vector3d>& origins, const std::vector<Eigen::Vector3f>& directions) {
  if (truth.dims() != g.dims || prediction.dims() != g.dims) throw Error("RayIoU: the grids differ in size from the grid");
  const std::vector<uint8_t>& t_labels = truth.labels();
  const std::vector<uint8_t>& p_labels = prediction.labels();
  const auto stops_prediction = [](uint8_t label) { return label != kEmpty && label != kIgnore; };
  // Blocks of kBlock³ voxels that hold a voxel either grid stops a ray at:
  // most of a query ray's way is empty air, passed over a block at a time
  // (docs/evaluation.md, "Speed").
  const std::array<int, 3> dims{g.dims[0], g.dims[1], g.dims[2]};
  const std::array<int, 3> blocks{(dims[0] + kBlock - 1) / kBlock, (dims[1] + kBlock - 1) / kBlock, (dims[2] + kBlock - 1) / kBlock};
  std::vector<uint8_t> busy(static_cast<size_t>(blocks[0]) * static_cast<size_t>(blocks[1]) * static_cast<size_t>(blocks[2]), 0);
  const auto block_index = [&](int i, int j, int k) {
    return (static_cast<size_t>(i) * static_cast<size_t>(blocks[1]) + static_cast<size_t>(j)) * static_cast<size_t>(blocks[2]) +
           static_cast<size_t>(k);
  };
  for (int i = 0; i < dims[0]; ++i)
    for (int j = 0; j < dims[1]; ++j)
      for (int k = 0; k < dims[2]; ++k) {
        const size_t v = g.linear_index(i, j, k);
        if (t_labels[v] != kEmpty || stops_prediction(p_labels[v])) busy[block_index(i / kBlock, j / kBlock, k / kBlock)] = 1;
      }
  // Long enough to leave the grid from any origin near it.
  const double reach = 2 * (g.max() - g.min).norm();
  std::vector<Eigen::Vector3d> units;  // once, not once an origin
  units.reserve(directions.size());
  for (const Eigen::Vector3f& d : directions) units.push_back(d.cast<double>().normalized());
  for (const Eigen::Vector3d& o : origins) {
    const double far = reach + (o - 0.5 * (g.min + g.max())).norm();
    const Eigen::Vector3d a = (o - g.min) / g.voxel_size;
    const double length = far / g.voxel_size;
    for (const Eigen::Vector3d& u : units) {
      const LatticeSegment s(a, a + length * u);
      double t0 = 0, t1 = 1;
      if (!s.clip(dims, t0, t1)) continue;
      Hit t_hit, p_hit;
      walk_lattice<kBlock>(s, {0, 0, 0}, blocks, t0, t1, [&](const std::array<int, 3>& b, double b_in, double b_out) {
        if (!busy[block_index(b[0], b[1], b[2])]) return true;
        const std::array<int, 3> lo{b[0] * kBlock, b[1] * kBlock, b[2] * kBlock};
        const std::array<int, 3> n{std::min(kBlock, dims[0] - lo[0]), std::min(kBlock, dims[1] - lo[1]), std::min(kBlock, dims[2] - lo[2])};
        return walk_lattice<1>(s, lo, n, b_in, b_out, [&](const std::array<int, 3>& c, double t_in, double) {
          const size_t v = g.linear_index(c[0], c[1], c[2]);
          if (!t_hit.found && t_labels[v] != kEmpty) t_hit = {true, t_labels[v], t_in};
          if (!p_hit.found && stops_prediction(p_labels[v])) p_hit = {true, p_labels[v], t_in};
          return !(t_hit.found && p_hit.found);
        });
      });
      if (!t_hit.found || t_hit.label == kIgnore) continue;  // free for the truth, or unknown: not scored
      add_ray(t_hit.label, t_hit.t * far, p_hit.found ? p_hit.label : kEmpty, p_hit.t * far);
    }
  }
}

void RayIouCounts::merge(const RayIouCounts& other) {
  rays_ += other.rays_;
  for (size_t c = 0; c < 256; ++c) {
    truth_[c] += other.truth_[c];
    predicted_[c] += other.predicted_[c];
    for (size_t t = 0; t < kRayIouThresholds.size(); ++t) agree_[t][c] += other.agree_[t][c];
  }
}

double RayIouCounts::class_iou(size_t threshold, uint8_t cls) const {
  const double agree = static_cast<double>(agree_.at(threshold)[cls]);
  const double either = static_cast<double>(truth_[cls] + predicted_[cls]) - agree;
  return either > 0 ? agree / either : std::numeric_limits<double>::quiet_NaN();
}

double RayIouCounts::rayiou(size_t threshold, const std::vector<uint8_t>& classes) const {
  double sum = 0;
  size_t n = 0;
  for (uint8_t c : classes)
    if (const double iou = class_iou(threshold, c); !std::isnan(iou)) sum += iou, ++n;
  return n ? sum / static_cast<double>(n) : std::numeric_limits<double>::quiet_NaN();
}

double RayIouCounts::rayiou(const std::vector<uint8_t>& classes) const {
  double sum = 0;
  size_t n = 0;
  for (size_t t = 0; t < kRayIouThresholds.size(); ++t)
    for (uint8_t c : classes)
      if (const double iou = class_iou(t, c); !std::isnan(iou)) sum += iou, ++n;
  return n ? sum / static_cast<double>(n) : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace wildocc
