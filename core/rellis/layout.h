#pragma once
// Names of the files and folders of a RELLIS-3D sequence (SPEC §1), in one place.
#include <cstdint>
#include <string>

namespace wildocc::layout {

inline constexpr const char* kScansDir = "os1_cloud_node_kitti_bin";
inline constexpr const char* kLabelsDir = "os1_cloud_node_semantickitti_label_id";
inline constexpr const char* kVelodyneScansDir = "vel_cloud_node_kitti_bin";
inline constexpr const char* kVelodyneLabelsDir = "vel_cloud_node_semantickitti_label_id";
inline constexpr const char* kImagesDir = "pylon_camera_node";
inline constexpr const char* kPoses = "poses.txt";
inline constexpr const char* kKittiCalib = "calib.txt";
inline constexpr const char* kCameraInfo = "camera_info.txt";
// Not in the release (whose tools hard-code the distortion): k1 k2 p1 p2 k3 on one line.
inline constexpr const char* kCameraDistortion = "camera_distortion.txt";
inline constexpr const char* kCameraTransform = "transforms.yaml";
inline constexpr const char* kCameraTransformKey = "os1_cloud_node-pylon_camera_node";
inline constexpr const char* kVelodyneTransform = "vel2os1.yaml";
inline constexpr const char* kVelodyneTransformKey = "vel2os1";
inline constexpr const char* kSplitFiles[3] = {"pt_train.lst", "pt_val.lst", "pt_test.lst"};

std::string frame_name(uint32_t frame);  // "000123"
std::string image_name(uint32_t frame, double stamp_seconds);  // "frame000123-1581624652_750.jpg"

}  // namespace wildocc::layout
