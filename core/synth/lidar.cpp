#include "core/synth/lidar.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "core/synth/random.h"

namespace wildocc::synth {

namespace {

double base_intensity(uint16_t raw_class) {
  switch (raw_class) {
    case raw::kGrass: return 0.0060;
    case raw::kDirt: return 0.0100;
    case raw::kMud: return 0.0045;
    case raw::kPuddle: return 0.0010;
    case raw::kTree: return 0.0080;
    case raw::kBush: return 0.0070;
    case raw::kBarrier: return 0.0150;
    case raw::kRubble: return 0.0090;
    case raw::kPole: return 0.0130;
    case raw::kFence: return 0.0110;
    default: return 0.0050;
  }
}

double azimuth_of(const Eigen::Vector3d& d) { return std::atan2(d.y(), d.x()); }

int bin_of(double azimuth, int bins) {
  int b = static_cast<int>(std::floor((azimuth + M_PI) / (2 * M_PI) * bins));
  return ((b % bins) + bins) % bins;
}

uint16_t noisy_label(const Scene& scene, const LidarConfig& c, const Eigen::Vector3d& p, uint16_t truth, Rng& rng) {
  uint16_t label = truth;
  if (rng.chance(c.boundary_noise)) {
    // Draws named, last coordinate first: the order GCC evaluated the
    // constructor's arguments in, so a seed's world is the one it always was
    // and the same under clang (which evaluates them first to last).
    const double jz = rng.normal(), jy = rng.normal(), jx = rng.normal();
    Eigen::Vector3d jitter(jx, jy, jz);
    jitter *= c.boundary_width * std::cbrt(rng.uniform()) / (jitter.norm() + 1e-12);
    if (auto neighbour = scene.class_at(p + jitter, 0.5 * c.boundary_width)) label = *neighbour;
  }
  if (rng.chance(c.random_noise)) {
    const auto& classes = scene.classes();
    label = classes[static_cast<size_t>(rng.uniform() * classes.size()) % classes.size()];
  }
  return label;
}

bool is_foliage(uint16_t raw_class) { return raw_class == raw::kTree || raw_class == raw::kBush; }

// Foliage whose return lies within 0.3 m of matter of another class (a point
// drawn at that distance in a random direction): the ragged edge of a crown
// or a bush, where labellers stop painting.
bool near_other_class(const Scene& scene, const Eigen::Vector3d& p, uint16_t raw_class, Rng& rng) {
  const double jz = rng.normal(), jy = rng.normal(), jx = rng.normal();
  Eigen::Vector3d offset(jx, jy, jz);
  offset *= 0.3 / (offset.norm() + 1e-12);
  const auto neighbour = scene.class_at(p + offset, 0.1);
  return neighbour && *neighbour != raw_class;
}

// The scale s with Σ min(1, s·wᵢ) = share · n: each return's chance of being
// left unlabelled is min(1, s·wᵢ), so the scan's expected void share is the
// setting whatever its mix of ranges and surfaces.
double void_scale(const std::vector<float>& weights, double share) {
  size_t n = 0;
  double total = 0;
  for (float w : weights)
    if (w > 0) ++n, total += w;
  if (n == 0 || share <= 0) return 0;
  if (share >= 1) return HUGE_VAL;
  const double target = share * static_cast<double>(n);
  double lo = 0, hi = target / total;
  const auto expected = [&](double s) {
    double sum = 0;
    for (float w : weights)
      if (w > 0) sum += std::min(1.0, s * w);
    return sum;
  };
  while (expected(hi) < target) hi *= 2;
  for (int step = 0; step < 60; ++step) (expected(0.5 * (lo + hi)) < target ? lo : hi) = 0.5 * (lo + hi);
  return hi;
}

}  // namespace

double void_weight(double range, bool foliage_edge, double incidence_cosine) {
  double w = 1.0 + (range / 20.0) * (range / 20.0);
  if (foliage_edge) w *= 3.0;
  if (incidence_cosine < 0.26) w *= 2.0;
  return w;
}

Eigen::Vector3d beam_direction(const LidarConfig& c, int beam, int column) {
  const double span = c.fov_up_deg - c.fov_down_deg;
  const double elevation = (c.fov_up_deg - span * beam / std::max(1, c.beams - 1)) * M_PI / 180.0;
  const double azimuth = -2.0 * M_PI * column / c.columns;
  return {std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth), std::sin(elevation)};
}

AzimuthIndex::AzimuthIndex(const Scene& scene, const Eigen::Vector3d& origin, double max_range, int bins)
    : bins_(static_cast<size_t>(bins)) {
  for (int id : scene.objects_near(origin.head<2>(), max_range)) {
    const auto& o = scene.objects()[static_cast<size_t>(id)];
    const Eigen::Vector2d offset = (o.center - origin).head<2>();
    const double distance = offset.norm();
    if (distance <= o.bound_radius * 1.01) {
      for (auto& bin : bins_) bin.push_back(id);
      continue;
    }
    const double centre = std::atan2(offset.y(), offset.x());
    const double half = std::asin(std::min(1.0, o.bound_radius / distance)) + M_PI / bins;
    const int b0 = static_cast<int>(std::floor((centre - half + M_PI) / (2 * M_PI) * bins));
    const int b1 = static_cast<int>(std::floor((centre + half + M_PI) / (2 * M_PI) * bins));
    for (int b = b0; b <= b1; ++b) bins_[static_cast<size_t>(((b % bins) + bins) % bins)].push_back(id);
  }
}

const std::vector<int>& AzimuthIndex::candidates(const Eigen::Vector3d& dir) const {
  return bins_[static_cast<size_t>(bin_of(azimuth_of(dir), static_cast<int>(bins_.size())))];
}

SimulatedScan simulate_lidar(const Scene& scene, const Eigen::Isometry3d& world_from_sensor, const LidarConfig& c,
                             uint64_t seed, uint32_t scan_index) {
  const size_t n = static_cast<size_t>(c.beams) * c.columns;
  SimulatedScan out;
  out.records.assign(n, LidarPoint{});
  out.labels.assign(n, 0);
  out.true_labels.assign(n, 0);
  std::vector<Eigen::Vector3f> world(n, Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN()));
  std::vector<Eigen::Vector3f> true_world(n);
  const Eigen::Vector3d origin = world_from_sensor.translation();
  const Eigen::Matrix3d rotation = world_from_sensor.linear();
  const AzimuthIndex index(scene, origin, c.max_range);
  // Leaving returns unlabelled draws from a stream of its own, so the
  // returns and their labels are those of the same seed without it.
  const bool with_void = c.void_share > 0;
  std::vector<float> void_weights(with_void ? n : 0, 0.0f);
  std::vector<double> void_draws(with_void ? n : 0, 1.0);
  tbb::parallel_for(tbb::blocked_range<int>(0, c.beams), [&](const tbb::blocked_range<int>& beams) {
    for (int beam = beams.begin(); beam != beams.end(); ++beam)
      for (int column = 0; column < c.columns; ++column) {
        const size_t record = static_cast<size_t>(beam) * c.columns + column;
        Rng rng(seed, 0x11DA5ull + scan_index, record);
        const Eigen::Vector3d local = beam_direction(c, beam, column);
        const Eigen::Vector3d dir = rotation * local;
        auto hit = scene.intersect(origin, dir, c.max_range, &index.candidates(dir), &rng);
        if (!hit || hit->t < c.min_range) continue;
        const bool water = hit->object < 0 && hit->raw_class == raw::kPuddle;
        if (rng.chance(water ? c.water_dropout : c.dropout)) continue;
        const double range = hit->t + c.range_noise * rng.normal();
        if (range <= c.min_range || range > c.max_range) continue;
        const Eigen::Vector3d p_local = local * range;
        const double incidence = std::abs(hit->normal.dot(dir));
        const double intensity =
            std::max(0.0, base_intensity(hit->raw_class) * (0.4 + 0.6 * incidence) * (1.0 + 0.1 * rng.normal()));
        out.records[record] = {static_cast<float>(p_local.x()), static_cast<float>(p_local.y()),
                               static_cast<float>(p_local.z()), static_cast<float>(intensity)};
        const Eigen::Vector3d p_world = origin + dir * range;
        out.true_labels[record] = hit->raw_class;
        out.labels[record] = noisy_label(scene, c, origin + dir * hit->t, hit->raw_class, rng);
        world[record] = p_world.cast<float>();
        true_world[record] = (origin + dir * hit->t).cast<float>();
        if (with_void) {
          Rng void_rng(seed, (1ull << 40) + scan_index, record);
          const bool edge = is_foliage(hit->raw_class) && near_other_class(scene, origin + dir * hit->t, hit->raw_class, void_rng);
          void_weights[record] = static_cast<float>(void_weight(range, edge, incidence));
          void_draws[record] = void_rng.uniform();
        }
      }
  });
  if (with_void) {
    const double scale = void_scale(void_weights, c.void_share);
    for (size_t record = 0; record < n; ++record)
      if (void_weights[record] > 0 && void_draws[record] < std::min(1.0, scale * void_weights[record])) out.labels[record] = 0;
  }
  out.world_points.reserve(n);
  for (size_t record = 0; record < n; ++record)
    if (!std::isnan(world[record].x())) {
      out.world_points.push_back(world[record]);
      out.true_world_points.push_back(true_world[record]);
      out.record_of_point.push_back(static_cast<uint32_t>(record));
    }
  return out;
}

}  // namespace wildocc::synth
