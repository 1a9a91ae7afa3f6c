#include "core/synth/truth.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "core/ontology/ontology.h"
#include "core/pipeline/camera_masks.h"

namespace wildocc::synth {

// ---- observed cells ------------------------------------------------------------

void ObservedCells::add(const std::vector<Eigen::Vector3f>& points) {
  for (const auto& p : points) {
    const auto ix = static_cast<int64_t>(std::floor(p.x() / kCell)), iy = static_cast<int64_t>(std::floor(p.y() / kCell)),
               iz = static_cast<int64_t>(std::floor(p.z() / kCell));
    const uint64_t key = (static_cast<uint64_t>(ix + detail::kBias) << 42) |
                         (static_cast<uint64_t>(iy + detail::kBias) << 21) | static_cast<uint64_t>(iz + detail::kBias);
    const int64_t tx = ix >= 0 ? ix / detail::kTileCells : (ix + 1) / detail::kTileCells - 1;
    const int64_t ty = iy >= 0 ? iy / detail::kTileCells : (iy + 1) / detail::kTileCells - 1;
    tiles_[tile_key(tx, ty)].push_back(key);
  }
}

void ObservedCells::finish() {
  for (auto& [key, cells] : tiles_) {
    std::sort(cells.begin(), cells.end());
    cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
  }
}

size_t ObservedCells::size() const {
  size_t n = 0;
  for (const auto& [key, cells] : tiles_) n += cells.size();
  return n;
}

namespace {

// The scan's grid seen from the world: voxel axes and half-size.
struct GridFrame {
  Eigen::Isometry3d world_from_ego, ego_from_world;
  double half;               // half voxel size
  double vertical_half;      // half extent of a voxel along world z
  Eigen::Vector3d half_vec;  // (half, half, half)
};

GridFrame make_frame(const Eigen::Isometry3d& world_from_sensor, const GridSpec& spec) {
  GridFrame f;
  f.world_from_ego = world_from_sensor * spec.sensor_to_ego.inverse();
  f.ego_from_world = f.world_from_ego.inverse();
  f.half = 0.5 * spec.voxel_size;
  f.vertical_half = f.half * f.world_from_ego.linear().row(2).cwiseAbs().sum();
  f.half_vec = Eigen::Vector3d::Constant(f.half);
  return f;
}

// Separating-axis test between an axis-aligned voxel and an oriented box.
bool box_overlaps_voxel(const Eigen::Vector3d& voxel_centre, const Eigen::Vector3d& h, const Eigen::Vector3d& centre,
                        const Eigen::Matrix3d& axes, const Eigen::Vector3d& e) {
  const Eigen::Vector3d t = centre - voxel_centre;
  const Eigen::Matrix3d abs_axes = axes.cwiseAbs().array() + 1e-12;
  for (int a = 0; a < 3; ++a)  // voxel axes
    if (std::abs(t[a]) > h[a] + abs_axes.row(a).dot(e)) return false;
  for (int b = 0; b < 3; ++b)  // box axes
    if (std::abs(t.dot(axes.col(b))) > abs_axes.col(b).dot(h) + e[b]) return false;
  for (int a = 0; a < 3; ++a)  // cross products
    for (int b = 0; b < 3; ++b) {
      const Eigen::Vector3d axis = Eigen::Vector3d::Unit(a).cross(axes.col(b));
      if (axis.squaredNorm() < 1e-12) continue;
      const double rv = h.dot(axis.cwiseAbs());
      double rb = 0;
      for (int c = 0; c < 3; ++c) rb += e[c] * std::abs(axes.col(c).dot(axis));
      if (std::abs(t.dot(axis)) > rv + rb) return false;
    }
  return true;
}

double distance_point_box(const Eigen::Vector3d& p, const Eigen::Vector3d& centre, const Eigen::Vector3d& h) {
  return ((p - centre).cwiseAbs() - h).cwiseMax(0.0).norm();
}

// Capsule (segment a–b, radius r) vs voxel: the distance from the segment to
// the box is convex along the segment, so a ternary search finds its minimum.
bool capsule_overlaps_voxel(const Eigen::Vector3d& voxel_centre, const Eigen::Vector3d& h, const Eigen::Vector3d& a,
                            const Eigen::Vector3d& b, double r) {
  double lo = 0, hi = 1;
  for (int it = 0; it < 40; ++it) {
    const double m1 = lo + (hi - lo) / 3, m2 = hi - (hi - lo) / 3;
    if (distance_point_box(a + m1 * (b - a), voxel_centre, h) < distance_point_box(a + m2 * (b - a), voxel_centre, h))
      hi = m2;
    else
      lo = m1;
  }
  return distance_point_box(a + 0.5 * (lo + hi) * (b - a), voxel_centre, h) <= r;
}

// Ellipsoid {p : |M (p − c)| ≤ 1} vs voxel: minimise the convex quadratic over
// the box by exact coordinate descent.
bool ellipsoid_overlaps_voxel(const Eigen::Vector3d& voxel_centre, const Eigen::Vector3d& h, const Eigen::Vector3d& c,
                              const Eigen::Matrix3d& q) {
  const Eigen::Vector3d lo = voxel_centre - h, hi = voxel_centre + h;
  Eigen::Vector3d p = c.cwiseMax(lo).cwiseMin(hi);
  for (int it = 0; it < 30; ++it)
    for (int a = 0; a < 3; ++a) {
      const Eigen::Vector3d d = p - c;
      const double off_diagonal = q.row(a).dot(d) - q(a, a) * d[a];
      p[a] = std::clamp(c[a] - off_diagonal / q(a, a), lo[a], hi[a]);
    }
  return (p - c).dot(q * (p - c)) <= 1.0 + 1e-9;
}

void add_terrain(const Scene& scene, const GridFrame& f, const GridSpec& spec, const Ontology& ontology,
                 std::vector<uint8_t>& labels) {
  const Terrain& terrain = scene.terrain();
  const Eigen::Matrix3d axes = f.world_from_ego.linear();
  tbb::parallel_for(0, spec.dims[0], [&](int i) {
    for (int j = 0; j < spec.dims[1]; ++j)
      for (int k = 0; k < spec.dims[2]; ++k) {
        const Eigen::Vector3d c = f.world_from_ego * spec.center(i, j, k);
        if (!terrain.covers(c.x(), c.y())) continue;
        const double gap = c.z() - terrain.height(c.x(), c.y());
        if (std::abs(gap) > f.vertical_half + 0.5) continue;
        // The surface is a plane at this scale: the box–plane test is exact.
        const Eigen::Vector3d n = terrain.normal(c.x(), c.y());
        const double reach = f.half * (axes.transpose() * n).cwiseAbs().sum();
        if (std::abs(gap * n.z()) <= reach)
          labels[spec.linear_index(i, j, k)] = ontology.to_occupancy(terrain.material(c.x(), c.y()));
      }
  });
}

bool object_overlaps_voxel(const SceneObject& o, const Eigen::Vector3d& voxel, const GridFrame& f,
                           const Eigen::Vector3d& c, const Eigen::Matrix3d& axes) {
  switch (o.shape) {
    case Shape::Box: return box_overlaps_voxel(voxel, f.half_vec, c, axes, o.half);
    case Shape::Cylinder: {
      const double core = std::max(0.0, o.half.z() - o.half.x());
      return capsule_overlaps_voxel(voxel, f.half_vec, c - axes.col(2) * core, c + axes.col(2) * core, o.half.x());
    }
    case Shape::Ellipsoid: {
      const Eigen::Matrix3d m = o.half.cwiseInverse().asDiagonal() * axes.transpose();
      return ellipsoid_overlaps_voxel(voxel, f.half_vec, c, m.transpose() * m);
    }
  }
  return false;
}

void add_object(const Scene& scene, const SceneObject& o, const GridFrame& f, const GridSpec& spec, uint8_t label,
                std::vector<uint8_t>& labels) {
  const Eigen::Vector3d c = f.ego_from_world * o.center;
  const Eigen::Matrix3d axes = f.ego_from_world.linear() * o.world_from_local;
  VoxelIndex lo, hi;
  for (int a = 0; a < 3; ++a) {
    lo[static_cast<size_t>(a)] = std::max(0, static_cast<int>(std::floor((c[a] - o.bound_radius - spec.min[a]) / spec.voxel_size)));
    hi[static_cast<size_t>(a)] = std::min(spec.dims[static_cast<size_t>(a)] - 1,
                                          static_cast<int>(std::floor((c[a] + o.bound_radius - spec.min[a]) / spec.voxel_size)));
    if (lo[static_cast<size_t>(a)] > hi[static_cast<size_t>(a)]) return;
  }
  for (int i = lo[0]; i <= hi[0]; ++i)
    for (int j = lo[1]; j <= hi[1]; ++j)
      for (int k = lo[2]; k <= hi[2]; ++k) {
        const Eigen::Vector3d voxel = spec.center(i, j, k);
        if (!object_overlaps_voxel(o, voxel, f, c, axes)) continue;
        // Matter below the ground surface is not part of the occupancy.
        const Eigen::Vector3d w = f.world_from_ego * voxel;
        if (w.z() + f.vertical_half < scene.terrain().height(w.x(), w.y())) continue;
        labels[spec.linear_index(i, j, k)] = label;
      }
}

}  // namespace

OccupancyGrid compute_truth(const Scene& scene, const Eigen::Isometry3d& world_from_sensor, const GridSpec& spec,
                            const Ontology& ontology) {
  const GridFrame f = make_frame(world_from_sensor, spec);
  OccupancyGrid grid(spec.dims);
  add_terrain(scene, f, spec, ontology, grid.labels());
  const Eigen::Vector3d grid_centre = f.world_from_ego * (0.5 * (spec.min + spec.max()));
  const double grid_radius = 0.5 * (spec.max() - spec.min).norm();
  std::vector<int> foliage, solids;
  for (int id : scene.objects_near(grid_centre.head<2>(), grid_radius))
    (scene.objects()[static_cast<size_t>(id)].extinction > 0 ? foliage : solids).push_back(id);
  // Solids are drawn last: where a trunk meets its crown or a bush touches a
  // barrier, the solid surface wins.
  for (const auto* group : {&foliage, &solids})
    for (int id : *group) {
      const auto& o = scene.objects()[static_cast<size_t>(id)];
      add_object(scene, o, f, spec, ontology.to_occupancy(o.raw_class), grid.labels());
    }
  return grid;
}

void add_hits_mask(OccupancyGrid& grid, const ObservedCells& observed, const Eigen::Isometry3d& world_from_sensor,
                   const GridSpec& spec) {
  const GridFrame f = make_frame(world_from_sensor, spec);
  std::vector<uint8_t> mask(grid.size(), 0);
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e18), hi = Eigen::Vector2d::Constant(-1e18);
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d p((corner & 1) ? spec.max().x() : spec.min.x(), (corner & 2) ? spec.max().y() : spec.min.y(),
                            (corner & 4) ? spec.max().z() : spec.min.z());
    const Eigen::Vector3d w = f.world_from_ego * p;
    lo = lo.cwiseMin(w.head<2>());
    hi = hi.cwiseMax(w.head<2>());
  }
  // A cell marks every voxel its 5 cm cube touches (the cube's bounding box
  // in the ego frame), so each voxel holding a return is marked, and a few
  // within 2.5 cm of one.
  const Eigen::Vector3d reach =
      f.ego_from_world.linear().cwiseAbs() * Eigen::Vector3d::Constant(0.5 * ObservedCells::kCell);
  auto index_range = [&](double lo_m, double hi_m, int axis, int& first, int& last) {
    first = std::max(0, static_cast<int>(std::floor((lo_m - spec.min[axis]) / spec.voxel_size)));
    last = std::min(spec.dims[static_cast<size_t>(axis)] - 1,
                    static_cast<int>(std::floor((hi_m - spec.min[axis]) / spec.voxel_size)));
    return first <= last;
  };
  observed.for_each_in(lo, hi, [&](const Eigen::Vector3d& w) {
    const Eigen::Vector3d c = f.ego_from_world * w;
    int i0, i1, j0, j1, k0, k1;
    if (!index_range(c.x() - reach.x(), c.x() + reach.x(), 0, i0, i1) ||
        !index_range(c.y() - reach.y(), c.y() + reach.y(), 1, j0, j1) ||
        !index_range(c.z() - reach.z(), c.z() + reach.z(), 2, k0, k1))
      return;
    for (int i = i0; i <= i1; ++i)
      for (int j = j0; j <= j1; ++j)
        for (int k = k0; k <= k1; ++k) mask[spec.linear_index(i, j, k)] = 1;
  });
  grid.set_mask("mask_lidar_hits", std::move(mask));
}

void add_lidar_mask(OccupancyGrid& grid, const std::vector<LidarRay>& rays, const Eigen::Isometry3d& world_from_sensor,
                    const GridSpec& spec) {
  grid.set_mask("mask_lidar", exact_lidar_mask(rays, spec, world_from_sensor * spec.sensor_to_ego.inverse()));
}

void add_camera_mask(OccupancyGrid& grid, const CameraMasker& camera) {
  std::vector<uint8_t> occupied(grid.size());
  for (size_t v = 0; v < grid.size(); ++v) occupied[v] = grid.labels()[v] != kEmpty;
  grid.set_mask(kMaskCamera, camera.mask(occupied));
}

}  // namespace wildocc::synth
