#include "core/synth/trajectory.h"

#include <cmath>

namespace wildocc::synth {

Eigen::Isometry3d body_pose_at(const Scene& scene, double x, const TrajectoryConfig& c) {
  const Terrain& t = scene.terrain();
  const Eigen::Vector2d centre(x, scene.trail_y(x));
  const Eigen::Vector2d forward = Eigen::Vector2d(1.0, scene.trail_slope(x)).normalized();
  const Eigen::Vector2d left(-forward.y(), forward.x());
  auto ground = [&](const Eigen::Vector2d& p) { return t.height(p.x(), p.y()); };
  const double rise = ground(centre + forward * c.wheelbase / 2) - ground(centre - forward * c.wheelbase / 2);
  const double tilt = ground(centre + left * c.track / 2) - ground(centre - left * c.track / 2);
  const Eigen::Vector3d x_axis = Eigen::Vector3d(forward.x(), forward.y(), rise / c.wheelbase).normalized();
  const Eigen::Vector3d y_guess = Eigen::Vector3d(left.x(), left.y(), tilt / c.track).normalized();
  const Eigen::Vector3d z_axis = x_axis.cross(y_guess).normalized();
  const Eigen::Vector3d y_axis = z_axis.cross(x_axis);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear().col(0) = x_axis;
  pose.linear().col(1) = y_axis;
  pose.linear().col(2) = z_axis;
  pose.translation() = Eigen::Vector3d(centre.x(), centre.y(), ground(centre)) + z_axis * c.sensor_height;
  return pose;
}

Poses make_trajectory(const Scene& scene, int scans, const TrajectoryConfig& c) {
  Poses poses;
  poses.reserve(static_cast<size_t>(scans));
  const Eigen::Isometry3d body_to_os1(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()));
  const double step = c.speed / c.rate_hz;
  double x = c.start_x;
  for (int i = 0; i < scans; ++i) {
    poses.push_back(body_pose_at(scene, x, c) * body_to_os1);
    // Advance by arc length along the trail centreline.
    x += step / std::sqrt(1.0 + std::pow(scene.trail_slope(x), 2));
  }
  return poses;
}

double trail_length_for(int scans, const TrajectoryConfig& c) {
  return c.start_x + scans * c.speed / c.rate_hz + 25.0;
}

}  // namespace wildocc::synth
