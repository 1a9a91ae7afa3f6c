#include "core/rellis/projection.h"

#include <cmath>

namespace wildocc {

std::vector<ImagePoint> project_to_image(const std::vector<Eigen::Vector3d>& points, const Calibration& calibration) {
  const Eigen::Isometry3d camera_from_lidar = calibration.lidar_to_camera();
  const CameraModel& cam = calibration.camera;
  std::vector<ImagePoint> out;
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d p = camera_from_lidar * points[i];
    // Beyond ~50° off axis the distortion polynomial folds back on itself.
    if (p.z() <= 0.2 || std::hypot(p.x(), p.y()) > 1.2 * p.z()) continue;
    const auto px = cam.project(p);
    if (!px || px->x() < -0.5 || px->y() < -0.5 || px->x() >= cam.width - 0.5 || px->y() >= cam.height - 0.5) continue;
    out.push_back({static_cast<float>(px->x()), static_cast<float>(px->y()), static_cast<float>(p.z()), static_cast<uint32_t>(i)});
  }
  return out;
}

std::vector<ImagePoint> project_scan(const Scan& scan, const Calibration& calibration) {
  std::vector<Eigen::Vector3d> points;
  points.reserve(scan.points.size());
  for (const auto& p : scan.points) points.emplace_back(p.x, p.y, p.z);
  return project_to_image(points, calibration);
}

}  // namespace wildocc

namespace wildocc {

std::vector<std::vector<Eigen::Vector3d>> camera_frustum(const Calibration& calibration, double depth) {
  const CameraModel& cam = calibration.camera;
  const Eigen::Isometry3d& lidar_from_camera = calibration.camera_to_lidar;
  const Eigen::Vector3d apex = lidar_from_camera.translation();
  std::vector<Eigen::Vector3d> corners;
  for (const auto& [u, v] : {std::pair{0.0, 0.0}, {cam.width - 1.0, 0.0}, {cam.width - 1.0, cam.height - 1.0}, {0.0, cam.height - 1.0}}) {
    const Eigen::Vector3d ray = cam.ray(u, v);
    corners.push_back(lidar_from_camera * (ray * (depth / ray.z())));
  }
  std::vector<std::vector<Eigen::Vector3d>> lines;
  for (const auto& c : corners) lines.push_back({apex, c});
  lines.push_back({corners[0], corners[1], corners[2], corners[3], corners[0]});
  return lines;
}

}  // namespace wildocc
