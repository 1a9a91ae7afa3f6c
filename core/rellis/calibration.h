#pragma once
// Sensor calibration of a RELLIS-3D sequence: camera intrinsics and
// distortion, camera↔LiDAR and Velodyne↔Ouster extrinsics, KITTI calib.txt.
#include <Eigen/Geometry>
#include <array>
#include <filesystem>
#include <map>
#include <optional>
#include <string>

namespace wildocc {

// Pinhole camera with OpenCV's radial-tangential distortion (k1 k2 p1 p2 k3).
struct CameraModel {
  double fx = 2813.643275, fy = 2808.326079, cx = 969.285772, cy = 624.049972;
  std::array<double, 5> distortion{-0.134313, -0.025905, 0.002181, 0.00084, 0.0};
  int width = 1920, height = 1200;

  // RELLIS-3D's pylon camera (SPEC §1).
  static CameraModel rellis();
  // The same lens on a resized image: intrinsics scale, distortion does not.
  CameraModel scaled_to(int new_width, int new_height) const;
  // Camera optical frame (x right, y down, z forward) → distorted pixel.
  // Empty when the point is behind the camera.
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& p_camera) const;
  // Distorted pixel → unit ray in the optical frame (iterative undistortion).
  Eigen::Vector3d ray(double u, double v) const;
};

struct Calibration {
  CameraModel camera;
  bool has_camera_info = false;
  // camera_info.txt holds no image size: it comes from the sequence's first
  // image. Without images the size is CameraModel's default, a guess.
  bool has_image_size = false;
  // transforms.yaml: the camera pose in the os1 frame (camera → LiDAR).
  Eigen::Isometry3d camera_to_lidar = Eigen::Isometry3d::Identity();
  bool has_camera_transform = false;
  // vel2os1.yaml: Velodyne → Ouster.
  Eigen::Isometry3d velodyne_to_lidar = Eigen::Isometry3d::Identity();
  bool has_velodyne_transform = false;
  // calib.txt: P0..P3 and Tr, 12 numbers each (identity in the release).
  std::map<std::string, std::array<double, 12>> kitti;
  // Where each value came from: "camera_info", "camera_distortion",
  // "camera_to_lidar", "velodyne_to_lidar", "kitti_calib" → file. A value
  // without an entry is a default (the distortion: the release's hard-coded one).
  std::map<std::string, std::filesystem::path> sources;

  Eigen::Isometry3d lidar_to_camera() const { return camera_to_lidar.inverse(); }
  // Both intrinsics and extrinsics were read: the camera can be used.
  bool camera_ready() const { return has_camera_info && has_camera_transform; }
  // Why the camera cannot be used ("no camera extrinsics (transforms.yaml)");
  // empty when it can.
  std::string camera_missing() const;
};

// The camera mount the synthetic world uses when none is given: looking along
// −X of the os1 frame, slightly above and behind the LiDAR origin.
Eigen::Isometry3d default_camera_to_lidar();

// Readers throw DataError naming the file on any malformed content.
CameraModel read_camera_info(const std::filesystem::path& camera_info,
                             const std::optional<std::filesystem::path>& distortion_file);
Eigen::Isometry3d read_transform_yaml(const std::filesystem::path& file, const std::string& key);
std::map<std::string, std::array<double, 12>> read_kitti_calib(const std::filesystem::path& file);
// Throws DataError(file, …) unless calib.txt's Tr (read from `file`) is
// absent or identity, each entry within 1e-6. Refused, not applied: poses.txt
// is read as os1 → world, as RELLIS-3D gives it (its Tr is identity). In KITTI,
// Tr is Velodyne → camera 0 and the poses are camera 0's, so a scan's pose
// would be pose · Tr; but the frames every other setting names (sensor_to_ego,
// transforms.yaml, the beam order) are os1's, so such a sequence would be
// wrong elsewhere even with its poses composed.
void check_kitti_tr_is_identity(const std::map<std::string, std::array<double, 12>>& calib,
                                const std::filesystem::path& file);

// An empty `distortion_file` writes none (the release has none).
void write_camera_info(const std::filesystem::path& camera_info, const std::filesystem::path& distortion_file,
                       const CameraModel& camera);
void write_transform_yaml(const std::filesystem::path& file, const std::string& key,
                          const Eigen::Isometry3d& transform);
void write_kitti_calib(const std::filesystem::path& file);  // the release's identity calib.txt

}  // namespace wildocc
