#include "core/synth/scene.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/synth/random.h"

namespace wildocc::synth {

namespace {

constexpr double kCell = 0.1;  // terrain raster spacing, metres

double smoothstep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

struct Puddle {
  Eigen::Vector2d center;
  double radius, depth, level = 0;
};

}  // namespace

// Builds a scene step by step; a class so the steps can share the state.
class SceneBuilder {
 public:
  explicit SceneBuilder(const SceneConfig& config) : config_(config), rng_(config.seed, 0xC0FFEE) {
    scene_.config_ = config;
  }

  Scene build() {
    choose_trail();
    choose_puddles();
    build_terrain();
    place_objects();
    scene_.build_object_index();
    collect_classes();
    return std::move(scene_);
  }

 private:
  void choose_trail() {
    const double amplitudes[4] = {3.0, 1.2, 0.0, 0.0}, wavelengths[4] = {60, 23, 1, 1};
    for (int k = 0; k < 4; ++k) {
      scene_.trail_a_[k] = amplitudes[k];
      scene_.trail_w_[k] = 2 * M_PI / wavelengths[k];
      scene_.trail_p_[k] = rng_.uniform(0, 2 * M_PI);
    }
  }

  void choose_puddles() {
    const int count = static_cast<int>(std::round(config_.puddles_per_100m * config_.trail_length / 100.0));
    for (int p = 0; p < count; ++p) {
      const double x = rng_.uniform(5, config_.trail_length + 10);
      const bool on_trail = rng_.chance(0.5);
      const double offset = on_trail ? rng_.uniform(-1.0, 1.0) : rng_.uniform(3, 14) * (rng_.chance(0.5) ? 1 : -1);
      puddles_.push_back({{x, scene_.trail_y(x) + offset}, rng_.uniform(0.8, 2.2), rng_.uniform(0.15, 0.3)});
    }
  }

  double relief(double x, double y) const {
    const uint64_t s = config_.seed;
    const double hills = config_.hill_amplitude * fractal_noise(s + 11, x / 45.0, y / 45.0, 3);
    const double bumps = 0.15 * fractal_noise(s + 23, x / 7.0, y / 7.0, 2);
    const double grain = 0.03 * value_noise(s + 37, x / 1.3, y / 1.3);
    // The trail is worn smooth: its small-scale relief is damped.
    const double off_trail = smoothstep(config_.trail_width * 0.5, config_.trail_width * 0.5 + 2.0,
                                        scene_.distance_to_trail(x, y));
    return hills + (0.3 + 0.7 * off_trail) * (bumps + grain);
  }

  void build_terrain() {
    double y_lo = 1e9, y_hi = -1e9;
    for (double x = 0; x <= config_.trail_length; x += 1.0) {
      y_lo = std::min(y_lo, scene_.trail_y(x));
      y_hi = std::max(y_hi, scene_.trail_y(x));
    }
    const Eigen::Vector2d lo(-config_.margin, y_lo - config_.margin);
    const Eigen::Vector2d hi(config_.trail_length + config_.margin, y_hi + config_.margin);
    const int nx = static_cast<int>(std::ceil((hi.x() - lo.x()) / kCell)) + 1;
    const int ny = static_cast<int>(std::ceil((hi.y() - lo.y()) / kCell)) + 1;
    scene_.terrain_ = Terrain(lo, kCell, nx, ny);
    for (auto& p : puddles_) p.level = relief(p.center.x(), p.center.y()) - 0.5 * p.depth;
    Terrain& t = scene_.terrain_;
    for (int iy = 0; iy < ny; ++iy)
      for (int ix = 0; ix < nx; ++ix) {
        const Eigen::Vector2d q = t.node_position(ix, iy);
        auto [height, material] = surface_at(q);
        t.node_height(ix, iy) = static_cast<float>(height);
        t.node_material(ix, iy) = material;
      }
    t.finish();
  }

  std::pair<double, uint16_t> surface_at(const Eigen::Vector2d& q) const {
    double h = relief(q.x(), q.y());
    bool mud_rim = false;
    for (const auto& p : puddles_) {
      const double d = (q - p.center).norm();
      if (d >= p.radius * 1.4) continue;
      mud_rim = true;
      if (d < p.radius) {
        const double f = 1 - (d / p.radius) * (d / p.radius);
        h -= p.depth * f * f;
        if (h < p.level) return {p.level, raw::kPuddle};
      }
    }
    const uint64_t s = config_.seed;
    const double d_trail = scene_.distance_to_trail(q.x(), q.y());
    const double edge = config_.trail_width * 0.5 + 0.35 * value_noise(s + 41, q.x() / 2.0, q.y() / 2.0);
    const double mud_field = fractal_noise(s + 53, q.x() / 5.0, q.y() / 5.0, 2);
    if (mud_rim || (d_trail < edge + 1.5 && mud_field > 0.35)) return {h, raw::kMud};
    if (d_trail < edge) return {h, raw::kDirt};
    if (fractal_noise(s + 67, q.x() / 12.0, q.y() / 12.0, 2) > 0.55) return {h, raw::kDirt};
    return {h, raw::kGrass};
  }

  double ground_under(const Eigen::Vector2d& c, double rx, double ry) const {
    double lowest = std::numeric_limits<double>::infinity();
    for (double dx : {-rx, 0.0, rx})
      for (double dy : {-ry, 0.0, ry}) lowest = std::min(lowest, scene_.terrain_.height(c.x() + dx, c.y() + dy));
    return lowest;
  }

  bool is_free(const Eigen::Vector2d& c, double radius) const {
    if (!scene_.terrain_.covers(c.x() - radius, c.y() - radius) || !scene_.terrain_.covers(c.x() + radius, c.y() + radius))
      return false;
    if (scene_.terrain_.material(c.x(), c.y()) == raw::kPuddle) return false;
    for (const auto& [center, r] : footprints_)
      if ((center - c).norm() < r + radius) return false;
    return true;
  }

  void add(SceneObject obj, const Eigen::Vector2d& footprint_center, double footprint_radius) {
    obj.world_from_local = Eigen::AngleAxisd(obj.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    obj.bound_radius = obj.shape == Shape::Cylinder ? std::hypot(obj.half.x(), obj.half.z()) : obj.half.norm();
    scene_.objects_.push_back(obj);
    if (footprint_radius > 0) footprints_.emplace_back(footprint_center, footprint_radius);
  }

  // Random position between min_off and max_off metres outside the trail's edge.
  Eigen::Vector2d random_spot(double min_off, double max_off) {
    const Eigen::Vector2d lo = scene_.terrain_.min(), hi = scene_.terrain_.max();
    for (int attempt = 0; attempt < 100; ++attempt) {
      // Named draws, last coordinate first (GCC's order of the constructor's
      // arguments, unspecified in C++): a seed's world is the same whatever the compiler.
      const double cy = rng_.uniform(lo.y(), hi.y()), cx = rng_.uniform(lo.x(), hi.x());
      Eigen::Vector2d c(cx, cy);
      const double off = scene_.distance_to_trail(c.x(), c.y()) - config_.trail_width * 0.5;
      if (off >= min_off && off <= max_off) return c;
    }
    return {rng_.uniform(lo.x(), hi.x()), rng_.uniform(lo.y(), hi.y())};
  }

  int count_for(double per_100m2) const {
    const Eigen::Vector2d extent = scene_.terrain_.max() - scene_.terrain_.min();
    return static_cast<int>(std::round(per_100m2 * extent.x() * extent.y() / 100.0));
  }

  void place_trees() {
    for (int n = count_for(config_.trees_per_100m2); n > 0; --n) {
      const Eigen::Vector2d c = random_spot(2.0, 1e9);
      const double crown_r = rng_.uniform(1.2, 2.4), trunk_r = rng_.uniform(0.12, 0.25);
      if (!is_free(c, crown_r * 0.8)) continue;
      const double ground = ground_under(c, trunk_r, trunk_r), trunk_h = rng_.uniform(2.0, 4.0);
      const double crown_rz = rng_.uniform(1.0, 2.0);
      SceneObject trunk{raw::kTree, Shape::Cylinder, {c.x(), c.y(), ground + trunk_h / 2 - 0.15},
                        {trunk_r, trunk_r, trunk_h / 2 + 0.15}, 0, 0, {88, 66, 46}};
      add(trunk, c, crown_r * 0.8);
      SceneObject crown{raw::kTree, Shape::Ellipsoid, {c.x(), c.y(), ground + trunk_h + 0.6 * crown_rz},
                        {crown_r, crown_r * rng_.uniform(0.8, 1.0), crown_rz}, rng_.uniform(0, M_PI),
                        rng_.uniform(1.5, 3.0), {46, 96, 38}};
      add(crown, c, 0);
    }
  }

  void place_bushes() {
    for (int n = count_for(config_.bushes_per_100m2); n > 0; --n) {
      const Eigen::Vector2d c = random_spot(0.3, 1e9);
      const double rz = rng_.uniform(0.4, 0.9), ry = rng_.uniform(0.5, 1.1), rx = rng_.uniform(0.5, 1.2);  // last first, as above
      const Eigen::Vector3d r(rx, ry, rz);
      if (!is_free(c, std::max(r.x(), r.y()))) continue;
      const double ground = scene_.terrain_.height(c.x(), c.y());
      add({raw::kBush, Shape::Ellipsoid, {c.x(), c.y(), ground + 0.6 * r.z()}, r, rng_.uniform(0, M_PI),
           rng_.uniform(4.0, 7.0), {72, 108, 48}},
          c, std::max(r.x(), r.y()));
    }
  }

  void place_barriers() {
    for (double x = config_.barrier_spacing * 0.5; x < config_.trail_length + 10; x += config_.barrier_spacing) {
      const double side = rng_.chance(0.5) ? 1 : -1;
      const double yaw = std::atan(scene_.trail_slope(x));
      const Eigen::Vector2d normal(-std::sin(yaw), std::cos(yaw));
      const Eigen::Vector2d c = Eigen::Vector2d(x, scene_.trail_y(x)) + side * (config_.trail_width * 0.5 + 1.0) * normal;
      if (!is_free(c, 1.0)) continue;
      const Eigen::Vector3d half(1.0, 0.3, 0.4);
      const double ground = ground_under(c, 1.0, 0.3);
      add({raw::kBarrier, Shape::Box, {c.x(), c.y(), ground + half.z() - 0.05}, half, yaw, 0, {186, 184, 172}}, c, 1.05);
    }
  }

  void place_rubble() {
    for (int n = count_for(config_.rubble_per_100m2); n > 0; --n) {
      const Eigen::Vector2d c = random_spot(0.2, 4.0);
      if (!is_free(c, 1.2)) continue;
      const int stones = 3 + static_cast<int>(rng_.uniform() * 5);
      for (int s = 0; s < stones; ++s) {
        const double py = rng_.uniform(-0.9, 0.9), px = rng_.uniform(-0.9, 0.9);  // last first, as above
        const Eigen::Vector2d p = c + Eigen::Vector2d(px, py);
        const double hz = rng_.uniform(0.06, 0.18), hy = rng_.uniform(0.08, 0.25), hx = rng_.uniform(0.08, 0.28);
        const Eigen::Vector3d half(hx, hy, hz);
        const double ground = ground_under(p, half.x(), half.y());
        add({raw::kRubble, Shape::Box, {p.x(), p.y(), ground + half.z() * 0.7}, half, rng_.uniform(0, M_PI), 0,
             {128, 118, 108}},
            p, 0);
      }
      footprints_.emplace_back(c, 1.2);
    }
  }

  void place_poles() {
    for (int n = 0; n < config_.poles; ++n) {
      const Eigen::Vector2d c = random_spot(0.5, 6.0);
      if (!is_free(c, 0.3)) continue;
      const double r = rng_.uniform(0.08, 0.12), h = rng_.uniform(3.0, 5.0);
      const double ground = ground_under(c, r, r);
      add({raw::kPole, Shape::Cylinder, {c.x(), c.y(), ground + h / 2 - 0.2}, {r, r, h / 2 + 0.2}, 0, 0, {150, 150, 152}},
          c, 0.3);
    }
  }

  void place_fences() {
    for (int n = 0; n < config_.fences; ++n) {
      const double x0 = rng_.uniform(0, config_.trail_length), length = rng_.uniform(6, 10);
      const double side = rng_.chance(0.5) ? 1 : -1, offset = rng_.uniform(5, 9);
      const double yaw = std::atan(scene_.trail_slope(x0));
      const Eigen::Vector2d dir(std::cos(yaw), std::sin(yaw)), normal(-dir.y(), dir.x());
      const Eigen::Vector2d start = Eigen::Vector2d(x0, scene_.trail_y(x0)) + side * (config_.trail_width * 0.5 + offset) * normal;
      const Eigen::Vector2d mid = start + dir * (length / 2);
      if (!is_free(mid, length / 2)) continue;
      for (double s = 0; s <= length + 1e-9; s += 2.0) {
        const Eigen::Vector2d p = start + dir * s;
        const double ground = ground_under(p, 0.05, 0.05);
        add({raw::kFence, Shape::Box, {p.x(), p.y(), ground + 0.55}, {0.05, 0.05, 0.65}, yaw, 0, {120, 96, 70}}, p, 0);
      }
      const double ground = scene_.terrain_.height(mid.x(), mid.y());
      for (double z : {0.5, 1.0})
        add({raw::kFence, Shape::Box, {mid.x(), mid.y(), ground + z}, {length / 2, 0.025, 0.05}, yaw, 0, {132, 104, 76}},
            mid, 0);
      footprints_.emplace_back(mid, length / 2);
    }
  }

  // A bush whose surface is `gap` from the partner's, on the side away from the trail.
  void add_bush_beside(const Eigen::Vector2d& partner, double partner_reach, const Eigen::Vector2d& away, double gap) {
    const double rz = rng_.uniform(0.4, 0.7), ry = rng_.uniform(0.5, 0.8), rx = rng_.uniform(0.5, 0.8);  // last first, as above
    const Eigen::Vector3d r(rx, ry, rz);
    const double yaw = std::atan2(away.y(), away.x());
    const Eigen::Vector2d c = partner + away * (partner_reach + gap + r.x());
    const double ground = scene_.terrain_.height(c.x(), c.y());
    add({raw::kBush, Shape::Ellipsoid, {c.x(), c.y(), ground + 0.6 * r.z()}, r, yaw, rng_.uniform(4.0, 7.0), {72, 108, 48}}, c,
        std::max(r.x(), r.y()));
  }

  void place_close_pairs() {
    const int pairs = static_cast<int>(std::round(config_.close_pairs_per_100m * config_.trail_length / 100.0));
    for (int n = 0; n < pairs; ++n) {
      const double x = (n + 0.5) * config_.trail_length / pairs, side = rng_.chance(0.5) ? 1 : -1;
      const double yaw = std::atan(scene_.trail_slope(x)), gap = rng_.uniform(0.2, 0.6);
      const Eigen::Vector2d along(std::cos(yaw), std::sin(yaw)), away = side * Eigen::Vector2d(-along.y(), along.x());
      const Eigen::Vector2d c = Eigen::Vector2d(x, scene_.trail_y(x)) + away * (config_.trail_width * 0.5 + rng_.uniform(1.5, 4.0));
      if (!is_free(c, 2.6)) continue;
      if (n % 2 == 0) {  // a barrier, the bush behind it
        const Eigen::Vector3d half(1.0, 0.3, 0.4);
        add({raw::kBarrier, Shape::Box, {c.x(), c.y(), ground_under(c, 1.0, 0.3) + half.z() - 0.05}, half, yaw, 0, {186, 184, 172}}, c, 0);
        add_bush_beside(c, half.y(), away, gap);
      } else {           // a thin trunk with its crown, the bush beside it
        const double trunk_r = rng_.uniform(0.1, 0.15), trunk_h = rng_.uniform(2.0, 3.0), ground = ground_under(c, trunk_r, trunk_r);
        add({raw::kTree, Shape::Cylinder, {c.x(), c.y(), ground + trunk_h / 2 - 0.15}, {trunk_r, trunk_r, trunk_h / 2 + 0.15}, 0, 0,
             {88, 66, 46}},
            c, 0);
        const double crown_r = rng_.uniform(1.0, 1.5), crown_rz = rng_.uniform(0.8, 1.2);
        add({raw::kTree, Shape::Ellipsoid, {c.x(), c.y(), ground + trunk_h + 0.6 * crown_rz}, {crown_r, crown_r, crown_rz}, 0,
             rng_.uniform(1.5, 3.0), {46, 96, 38}},
            c, 0);
        add_bush_beside(c, trunk_r, away, gap);
      }
      footprints_.emplace_back(c, 2.6);
    }
  }

  void place_objects() {
    place_close_pairs();  // first, while there is room; with none asked for it draws nothing
    place_barriers();
    place_fences();
    place_poles();
    place_rubble();
    place_trees();
    place_bushes();
  }

  void collect_classes() {
    auto& classes = scene_.classes_;
    classes = {raw::kGrass, raw::kDirt, raw::kMud};
    if (!puddles_.empty()) classes.push_back(raw::kPuddle);
    for (const auto& o : scene_.objects_)
      if (std::find(classes.begin(), classes.end(), o.raw_class) == classes.end()) classes.push_back(o.raw_class);
  }

  SceneConfig config_;
  Rng rng_;
  Scene scene_;
  std::vector<Puddle> puddles_;
  std::vector<std::pair<Eigen::Vector2d, double>> footprints_;
};

Scene Scene::generate(const SceneConfig& config) { return SceneBuilder(config).build(); }

double Scene::trail_y(double x) const {
  double y = 0;
  for (size_t k = 0; k < trail_a_.size(); ++k) y += trail_a_[k] * std::sin(trail_w_[k] * x + trail_p_[k]);
  return y;
}

double Scene::trail_slope(double x) const {
  double s = 0;
  for (size_t k = 0; k < trail_a_.size(); ++k) s += trail_a_[k] * trail_w_[k] * std::cos(trail_w_[k] * x + trail_p_[k]);
  return s;
}

double Scene::distance_to_trail(double x, double y) const {
  return std::abs(y - trail_y(x)) / std::sqrt(1 + trail_slope(x) * trail_slope(x));
}

void Scene::build_object_index() {
  bucket_origin_ = terrain_.min();
  const Eigen::Vector2d extent = terrain_.max() - terrain_.min();
  bucket_nx_ = static_cast<int>(extent.x() / bucket_size_) + 1;
  bucket_ny_ = static_cast<int>(extent.y() / bucket_size_) + 1;
  buckets_.assign(static_cast<size_t>(bucket_nx_) * bucket_ny_, {});
  for (size_t id = 0; id < objects_.size(); ++id) {
    const auto& o = objects_[id];
    const int x0 = std::max(0, static_cast<int>((o.center.x() - o.bound_radius - bucket_origin_.x()) / bucket_size_));
    const int x1 = std::min(bucket_nx_ - 1, static_cast<int>((o.center.x() + o.bound_radius - bucket_origin_.x()) / bucket_size_));
    const int y0 = std::max(0, static_cast<int>((o.center.y() - o.bound_radius - bucket_origin_.y()) / bucket_size_));
    const int y1 = std::min(bucket_ny_ - 1, static_cast<int>((o.center.y() + o.bound_radius - bucket_origin_.y()) / bucket_size_));
    for (int by = y0; by <= y1; ++by)
      for (int bx = x0; bx <= x1; ++bx) buckets_[static_cast<size_t>(by) * bucket_nx_ + bx].push_back(static_cast<int>(id));
  }
}

std::vector<int> Scene::objects_near(const Eigen::Vector2d& p, double radius) const {
  std::vector<int> out;
  const int x0 = std::max(0, static_cast<int>(std::floor((p.x() - radius - bucket_origin_.x()) / bucket_size_)));
  const int x1 = std::min(bucket_nx_ - 1, static_cast<int>(std::floor((p.x() + radius - bucket_origin_.x()) / bucket_size_)));
  const int y0 = std::max(0, static_cast<int>(std::floor((p.y() - radius - bucket_origin_.y()) / bucket_size_)));
  const int y1 = std::min(bucket_ny_ - 1, static_cast<int>(std::floor((p.y() + radius - bucket_origin_.y()) / bucket_size_)));
  for (int by = y0; by <= y1; ++by)
    for (int bx = x0; bx <= x1; ++bx)
      for (int id : buckets_[static_cast<size_t>(by) * bucket_nx_ + bx]) {
        const auto& o = objects_[static_cast<size_t>(id)];
        if ((o.center.head<2>() - p).norm() <= radius + o.bound_radius) out.push_back(id);
      }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::optional<double> Scene::intersect_terrain(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max) const {
  double g = o.z() - terrain_.height(o.x(), o.y());
  if (g <= 0) return 0.0;
  const double rate = terrain_.lipschitz() * std::hypot(d.x(), d.y()) - d.z();
  if (rate <= 0) return std::nullopt;  // the ray climbs faster than any slope
  double t = 0;
  // Lipschitz steps: the gap above the terrain cannot close faster than
  // `rate` per metre along the ray, so no crossing is skipped.
  while (true) {
    const double t_prev = t;
    t += std::max(g / rate, 0.005);
    if (t > t_max) return std::nullopt;
    const Eigen::Vector3d p = o + t * d;
    if (!terrain_.covers(p.x(), p.y())) return std::nullopt;
    g = p.z() - terrain_.height(p.x(), p.y());
    if (g < 0) {
      double lo = t_prev, hi = t;
      for (int it = 0; it < 14; ++it) {
        const double mid = 0.5 * (lo + hi);
        const Eigen::Vector3d m = o + mid * d;
        (m.z() - terrain_.height(m.x(), m.y()) < 0 ? hi : lo) = mid;
      }
      return hi;
    }
  }
}

std::optional<Hit> Scene::intersect(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_max,
                                    const std::vector<int>* candidates, Rng* rng) const {
  std::optional<Hit> best;
  if (auto t = intersect_terrain(o, d, t_max)) {
    const Eigen::Vector3d p = o + *t * d;
    best = Hit{*t, terrain_.material(p.x(), p.y()), terrain_.normal(p.x(), p.y()), -1, {}};
    t_max = *t;
  }
  auto test = [&](int id) {
    const SceneObject& obj = objects_[static_cast<size_t>(id)];
    Eigen::Vector3d normal;
    auto span = intersect_object(obj, o, d, &normal);
    if (!span) return;
    double t = std::max(span->first, 0.0);
    if (t >= t_max) return;
    if (obj.extinction > 0 && rng) {
      t += -std::log(rng->uniform() + 1e-12) / obj.extinction;
      if (t >= std::min(span->second, t_max)) return;
      normal = -d;  // a leaf faces the beam on average
    }
    t_max = t;
    best = Hit{t, obj.raw_class, normal, id, obj.albedo};
  };
  if (candidates) {
    for (int id : *candidates) test(id);
  } else {
    for (size_t id = 0; id < objects_.size(); ++id) test(static_cast<int>(id));
  }
  return best;
}

std::optional<uint16_t> Scene::class_at(const Eigen::Vector3d& p, double tolerance) const {
  std::optional<uint16_t> found;
  double smallest = std::numeric_limits<double>::infinity();
  for (int id : objects_near(p.head<2>(), tolerance)) {
    const auto& obj = objects_[static_cast<size_t>(id)];
    if (obj.bound_radius < smallest && object_contains(obj, p, obj.extinction > 0 ? 0.0 : tolerance)) {
      smallest = obj.bound_radius;
      found = obj.raw_class;
    }
  }
  if (found) return found;
  if (terrain_.covers(p.x(), p.y()) && std::abs(p.z() - terrain_.height(p.x(), p.y())) < tolerance)
    return terrain_.material(p.x(), p.y());
  return std::nullopt;
}

}  // namespace wildocc::synth
