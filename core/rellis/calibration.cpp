#include "core/rellis/calibration.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "core/common/atomic_file.h"
#include "core/common/error.h"
#include "core/rellis/text_numbers.h"

namespace wildocc {
namespace fs = std::filesystem;

CameraModel CameraModel::rellis() { return CameraModel{}; }

CameraModel CameraModel::scaled_to(int new_width, int new_height) const {
  CameraModel scaled = *this;
  const double sx = static_cast<double>(new_width) / width, sy = static_cast<double>(new_height) / height;
  scaled.fx *= sx;
  scaled.cx = (cx + 0.5) * sx - 0.5;
  scaled.fy *= sy;
  scaled.cy = (cy + 0.5) * sy - 0.5;
  scaled.width = new_width;
  scaled.height = new_height;
  return scaled;
}

std::optional<Eigen::Vector2d> CameraModel::project(const Eigen::Vector3d& p) const {
  if (p.z() <= 1e-6) return std::nullopt;
  const double x = p.x() / p.z(), y = p.y() / p.z();
  const auto& [k1, k2, p1, p2, k3] = distortion;
  const double r2 = x * x + y * y;
  const double radial = 1 + k1 * r2 + k2 * r2 * r2 + k3 * r2 * r2 * r2;
  const double xd = x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x);
  const double yd = y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y;
  return Eigen::Vector2d(fx * xd + cx, fy * yd + cy);
}

Eigen::Vector3d CameraModel::ray(double u, double v) const {
  const double xd = (u - cx) / fx, yd = (v - cy) / fy;
  const auto& [k1, k2, p1, p2, k3] = distortion;
  double x = xd, y = yd;
  // Fixed-point undistortion, as OpenCV's undistortPoints does; converges in a
  // few iterations for RELLIS's mild barrel distortion.
  for (int it = 0; it < 20; ++it) {
    const double r2 = x * x + y * y;
    const double radial = 1 + k1 * r2 + k2 * r2 * r2 + k3 * r2 * r2 * r2;
    const double dx = 2 * p1 * x * y + p2 * (r2 + 2 * x * x);
    const double dy = p1 * (r2 + 2 * y * y) + 2 * p2 * x * y;
    x = (xd - dx) / radial;
    y = (yd - dy) / radial;
  }
  return Eigen::Vector3d(x, y, 1.0).normalized();
}

std::string Calibration::camera_missing() const {
  if (camera_ready()) return "";
  if (!has_camera_info && !has_camera_transform) return "no camera intrinsics (camera_info.txt) nor extrinsics (transforms.yaml)";
  return has_camera_info ? "no camera extrinsics (transforms.yaml)" : "no camera intrinsics (camera_info.txt)";
}

Eigen::Isometry3d default_camera_to_lidar() {
  // Columns: camera x (right) = +Y_os1, camera y (down) = −Z_os1, camera z (forward) = −X_os1.
  Eigen::Matrix3d r;
  r << 0, 0, -1,  //
      1, 0, 0,    //
      0, -1, 0;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = r;
  t.translation() = Eigen::Vector3d(-0.10, 0.03, -0.22);
  return t;
}

CameraModel read_camera_info(const fs::path& camera_info, const std::optional<fs::path>& distortion_file) {
  CameraModel camera = CameraModel::rellis();
  const auto values = parse_numbers(read_file(camera_info), camera_info);
  if (values.size() != 4)
    throw DataError(camera_info, "expected 4 numbers (fx fy cx cy), found " + std::to_string(values.size()));
  camera.fx = values[0];
  camera.fy = values[1];
  camera.cx = values[2];
  camera.cy = values[3];
  if (camera.fx <= 0 || camera.fy <= 0) throw DataError(camera_info, "focal lengths must be positive");
  if (distortion_file) {
    const auto d = parse_numbers(read_file(*distortion_file), *distortion_file);
    if (d.size() != 5)
      throw DataError(*distortion_file, "expected 5 numbers (k1 k2 p1 p2 k3), found " + std::to_string(d.size()));
    std::copy(d.begin(), d.end(), camera.distortion.begin());
  }
  return camera;
}

Eigen::Isometry3d read_transform_yaml(const fs::path& file, const std::string& key) {
  try {
    YAML::Node root = YAML::LoadFile(file.string());
    YAML::Node entry = root[key];
    if (!entry) throw DataError(file, "missing key '" + key + "'");
    YAML::Node q = entry["q"], t = entry["t"];
    if (!q || !t) throw DataError(file, key + ": needs q {w,x,y,z} and t {x,y,z}");
    Eigen::Quaterniond rotation(q["w"].as<double>(), q["x"].as<double>(), q["y"].as<double>(), q["z"].as<double>());
    if (!std::isfinite(rotation.norm()) || rotation.norm() < 1e-9) throw DataError(file, key + ": degenerate quaternion");
    Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
    transform.linear() = rotation.normalized().toRotationMatrix();
    transform.translation() = Eigen::Vector3d(t["x"].as<double>(), t["y"].as<double>(), t["z"].as<double>());
    return transform;
  } catch (const YAML::Exception& e) {
    throw DataError(file, std::string("invalid transform YAML: ") + e.what());
  }
}

std::map<std::string, std::array<double, 12>> read_kitti_calib(const fs::path& file) {
  std::map<std::string, std::array<double, 12>> calib;
  std::istringstream in(read_file(file));
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    const auto colon = line.find(':');
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    if (colon == std::string::npos) throw DataError(file, "line " + std::to_string(line_number) + ": expected 'KEY: 12 numbers'");
    const auto values = parse_numbers(line.substr(colon + 1), file);
    if (values.size() != 12)
      throw DataError(file, "line " + std::to_string(line_number) + ": expected 12 numbers, found " +
                                std::to_string(values.size()));
    std::array<double, 12> m{};
    std::copy(values.begin(), values.end(), m.begin());
    calib[line.substr(0, colon)] = m;
  }
  return calib;
}

void check_kitti_tr_is_identity(const std::map<std::string, std::array<double, 12>>& calib, const fs::path& file) {
  const auto tr = calib.find("Tr");
  if (tr == calib.end()) return;
  const std::array<double, 12> identity{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
  double largest = 0;
  bool is_identity = true;
  for (size_t n = 0; n < identity.size(); ++n) {
    const double off = std::abs(tr->second[n] - identity[n]);
    is_identity = is_identity && off <= 1e-6;  // false for a NaN too
    largest = std::max(largest, off);
  }
  if (is_identity) return;
  std::ostringstream off;
  off << std::setprecision(6) << largest;
  throw DataError(file, "Tr is not identity (an entry is " + off.str() +
                            " off): poses.txt is read as os1 → world, as RELLIS-3D gives it with Tr identity, and "
                            "Tr is not applied; a KITTI Tr (Velodyne → camera 0, the poses camera 0's) needs the "
                            "poses written as scan → world (pose · Tr) and Tr as identity");
}

void write_camera_info(const fs::path& camera_info, const fs::path& distortion_file, const CameraModel& camera) {
  std::ostringstream info;
  info << std::fixed << std::setprecision(6) << camera.fx << ' ' << camera.fy << ' ' << camera.cx << ' ' << camera.cy
       << '\n';
  write_file_atomically(camera_info, info.str());
  if (distortion_file.empty()) return;
  std::ostringstream dist;
  dist << std::setprecision(9);
  for (size_t i = 0; i < camera.distortion.size(); ++i) dist << (i ? " " : "") << camera.distortion[i];
  dist << '\n';
  write_file_atomically(distortion_file, dist.str());
}

void write_transform_yaml(const fs::path& file, const std::string& key, const Eigen::Isometry3d& transform) {
  const Eigen::Quaterniond q(transform.linear());
  const Eigen::Vector3d t = transform.translation();
  std::ostringstream out;
  out << std::setprecision(12) << key << ":\n  q:\n    w: " << q.w() << "\n    x: " << q.x() << "\n    y: " << q.y()
      << "\n    z: " << q.z() << "\n  t:\n    x: " << t.x() << "\n    y: " << t.y() << "\n    z: " << t.z() << "\n";
  write_file_atomically(file, out.str());
}

void write_kitti_calib(const fs::path& file) {
  std::ostringstream out;
  const char* identity = "1 0 0 0 0 1 0 0 0 0 1 0";
  for (const char* key : {"P0", "P1", "P2", "P3", "Tr"}) out << key << ": " << identity << '\n';
  write_file_atomically(file, out.str());
}

}  // namespace wildocc
