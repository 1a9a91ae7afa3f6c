// Ray and point tests against the scene's primitives (box, vertical
// cylinder, ellipsoid), each posed by a centre and a yaw.
#include <cmath>
#include <limits>

#include "core/synth/scene.h"

namespace wildocc::synth {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

std::optional<std::pair<double, double>> box_interval(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                                      const Eigen::Vector3d& half, Eigen::Vector3d* normal) {
  double t0 = -kInf, t1 = kInf;
  int axis = 0;
  double sign = 1;
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-12) {
      if (std::abs(o[a]) > half[a]) return std::nullopt;
      continue;
    }
    double ta = (-half[a] - o[a]) / d[a], tb = (half[a] - o[a]) / d[a];
    double s = -1;
    if (ta > tb) {
      std::swap(ta, tb);
      s = 1;
    }
    if (ta > t0) {
      t0 = ta;
      axis = a;
      sign = s;
    }
    t1 = std::min(t1, tb);
  }
  if (t0 > t1 || t1 < 0) return std::nullopt;
  if (normal) {
    *normal = Eigen::Vector3d::Zero();
    (*normal)[axis] = sign;
  }
  return std::make_pair(t0, t1);
}

std::optional<std::pair<double, double>> cylinder_interval(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                                           double r, double h, Eigen::Vector3d* normal) {
  double s0 = -kInf, s1 = kInf;  // side
  const double a = d.x() * d.x() + d.y() * d.y();
  const double c = o.x() * o.x() + o.y() * o.y() - r * r;
  if (a < 1e-12) {
    if (c > 0) return std::nullopt;
  } else {
    const double b = 2 * (o.x() * d.x() + o.y() * d.y());
    const double disc = b * b - 4 * a * c;
    if (disc < 0) return std::nullopt;
    const double q = std::sqrt(disc);
    s0 = (-b - q) / (2 * a);
    s1 = (-b + q) / (2 * a);
  }
  double z0 = -kInf, z1 = kInf;  // caps
  if (std::abs(d.z()) < 1e-12) {
    if (std::abs(o.z()) > h) return std::nullopt;
  } else {
    z0 = (-h - o.z()) / d.z();
    z1 = (h - o.z()) / d.z();
    if (z0 > z1) std::swap(z0, z1);
  }
  const double t0 = std::max(s0, z0), t1 = std::min(s1, z1);
  if (t0 > t1 || t1 < 0) return std::nullopt;
  if (normal) {
    const Eigen::Vector3d p = o + t0 * d;
    if (s0 >= z0) *normal = Eigen::Vector3d(p.x(), p.y(), 0).normalized();
    else *normal = Eigen::Vector3d(0, 0, d.z() > 0 ? -1 : 1);
  }
  return std::make_pair(t0, t1);
}

std::optional<std::pair<double, double>> ellipsoid_interval(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                                            const Eigen::Vector3d& radii, Eigen::Vector3d* normal) {
  const Eigen::Vector3d os = o.cwiseQuotient(radii), ds = d.cwiseQuotient(radii);
  const double a = ds.squaredNorm(), b = 2 * os.dot(ds), c = os.squaredNorm() - 1;
  const double disc = b * b - 4 * a * c;
  if (disc < 0) return std::nullopt;
  const double q = std::sqrt(disc);
  const double t0 = (-b - q) / (2 * a), t1 = (-b + q) / (2 * a);
  if (t1 < 0) return std::nullopt;
  if (normal) *normal = (o + t0 * d).cwiseQuotient(radii.cwiseProduct(radii)).normalized();
  return std::make_pair(t0, t1);
}
}  // namespace

std::optional<std::pair<double, double>> intersect_object(const SceneObject& obj, const Eigen::Vector3d& origin,
                                                          const Eigen::Vector3d& dir, Eigen::Vector3d* entry_normal) {
  const Eigen::Matrix3d& r = obj.world_from_local;
  const Eigen::Vector3d o = r.transpose() * (origin - obj.center), d = r.transpose() * dir;
  Eigen::Vector3d n_local;
  std::optional<std::pair<double, double>> span;
  switch (obj.shape) {
    case Shape::Box: span = box_interval(o, d, obj.half, entry_normal ? &n_local : nullptr); break;
    case Shape::Cylinder: span = cylinder_interval(o, d, obj.half.x(), obj.half.z(), entry_normal ? &n_local : nullptr); break;
    case Shape::Ellipsoid: span = ellipsoid_interval(o, d, obj.half, entry_normal ? &n_local : nullptr); break;
  }
  if (span && entry_normal) *entry_normal = r * n_local;
  return span;
}

bool object_contains(const SceneObject& obj, const Eigen::Vector3d& p, double tol) {
  const Eigen::Vector3d q = obj.world_from_local.transpose() * (p - obj.center);
  switch (obj.shape) {
    case Shape::Box:
      return std::abs(q.x()) <= obj.half.x() + tol && std::abs(q.y()) <= obj.half.y() + tol &&
             std::abs(q.z()) <= obj.half.z() + tol;
    case Shape::Cylinder:
      return std::hypot(q.x(), q.y()) <= obj.half.x() + tol && std::abs(q.z()) <= obj.half.z() + tol;
    case Shape::Ellipsoid:
      return q.cwiseQuotient(obj.half + Eigen::Vector3d::Constant(tol)).squaredNorm() <= 1.0;
  }
  return false;
}

}  // namespace wildocc::synth
