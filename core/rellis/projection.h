#pragma once
// LiDAR points and voxel centres projected into the camera image through
// transforms.yaml, the intrinsics and the distortion.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/rellis/calibration.h"
#include "core/rellis/scan.h"

namespace wildocc {

struct ImagePoint {
  float u = 0, v = 0;   // pixel (distorted), origin at the top-left pixel centre
  float depth = 0;      // metres along the optical axis
  uint32_t source = 0;  // index of the projected point
};

// Points in the os1 frame; keeps those in front of the camera, inside the
// lens's valid cone and inside the image.
std::vector<ImagePoint> project_to_image(const std::vector<Eigen::Vector3d>& sensor_points, const Calibration& calibration);
std::vector<ImagePoint> project_scan(const Scan& scan, const Calibration& calibration);

// The camera's viewing frustum out to `depth` metres, in the os1 frame: the
// apex then the four image corners, as polylines (edges and far rectangle).
std::vector<std::vector<Eigen::Vector3d>> camera_frustum(const Calibration& calibration, double depth);

}  // namespace wildocc
