#pragma once
// mask_camera (docs/conventions.md, "Visibility masks"): the voxels of a
// scan's grid that a ray of its camera reaches before or at the first
// occupied voxel of that scan's labels; the occluding voxel itself is seen.
// Rays through pixel centres, the lens's distortion undone
// (CameraModel::ray), from the camera's centre in the grid's ego frame
// (sensor_to_ego · transforms.yaml), walked by exact voxel traversal.
//
// The camera is fixed to the robot, so the rays are the same in every scan's
// grid: they are built once and each scan walks them through its own labels.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "core/grid/grid_spec.h"

namespace wildocc {

struct Calibration;

inline constexpr const char* kMaskCamera = "mask_camera";
// The pixel step generate samples at: a voxel at the grid's far corner still
// spans this many sampled rays along each image axis (measured against every
// pixel in docs/ground-truth-pipeline.md, "Visibility masks").
inline constexpr double kCameraRaysPerVoxel = 2.0;

// Why generate writes no mask_camera for a sequence of this calibration
// ("no camera extrinsics (transforms.yaml)", "no camera image: ..."); empty
// when it does.
std::string camera_mask_unavailable(const Calibration& calibration);

class CameraMasker {
 public:
  // Every `pixel_step`-th pixel along u and v from pixel (0, 0), and the last
  // column and row; 1: every pixel of the image. Throws Error when the
  // calibration cannot place the camera (Calibration::camera_ready).
  CameraMasker(const GridSpec& grid, const Calibration& calibration, int pixel_step);

  // The largest step at which a voxel at the grid corner farthest from the
  // camera spans kCameraRaysPerVoxel rays: floor(f · voxel / distance / 2),
  // f the smaller focal length in pixels; at least 1.
  static int pixel_step_for(const GridSpec& grid, const Calibration& calibration);

  // `occupied`: one byte per voxel of the grid, C order, non-zero = occupied.
  // Returns 1 for each voxel a ray passes through up to and including the
  // first occupied voxel on it. Parallel over the rays; the same result
  // whatever the thread count (a union).
  std::vector<uint8_t> mask(const std::vector<uint8_t>& occupied) const;

  size_t rays() const { return ends_.size(); }
  int pixel_step() const { return pixel_step_; }
  const Eigen::Vector3d& camera_in_ego() const { return origin_; }

 private:
  GridSpec grid_;
  int pixel_step_;
  Eigen::Vector3d origin_;             // ego frame, metres
  Eigen::Vector3d origin_voxels_;      // the same in voxel units
  std::vector<Eigen::Vector3d> ends_;  // voxel units: each ray cut past the grid's far corner
};

// A labels list (flat voxel indices) as the occupied bytes CameraMasker takes.
std::vector<uint8_t> occupied_voxels(const GridSpec& grid, const std::vector<uint32_t>& voxels);

}  // namespace wildocc
