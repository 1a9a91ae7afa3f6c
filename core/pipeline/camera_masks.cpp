#include "core/pipeline/camera_masks.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>

#include "core/common/error.h"
#include "core/grid/voxel_traversal.h"
#include "core/rellis/calibration.h"

namespace wildocc {

namespace {
// Pixel positions 0, step, 2·step, … and the last one.
std::vector<int> sampled_pixels(int size, int step) {
  std::vector<int> at;
  for (int p = 0; p < size; p += step) at.push_back(p);
  if (at.back() != size - 1) at.push_back(size - 1);
  return at;
}

double farthest_corner(const GridSpec& grid, const Eigen::Vector3d& from) {
  double farthest = 0;
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d p((corner & 1) ? grid.max().x() : grid.min.x(), (corner & 2) ? grid.max().y() : grid.min.y(),
                            (corner & 4) ? grid.max().z() : grid.min.z());
    farthest = std::max(farthest, (p - from).norm());
  }
  return farthest;
}

Eigen::Isometry3d ego_from_camera(const GridSpec& grid, const Calibration& calibration) {
  if (!calibration.camera_ready()) throw Error("mask_camera: " + calibration.camera_missing());
  return grid.sensor_to_ego * calibration.camera_to_lidar;
}
}  // namespace

std::string camera_mask_unavailable(const Calibration& calibration) {
  if (!calibration.camera_ready()) return calibration.camera_missing();
  if (!calibration.has_image_size) return "no camera image to take the image size from (camera_info.txt holds none)";
  return "";
}

CameraMasker::CameraMasker(const GridSpec& grid, const Calibration& calibration, int pixel_step)
    : grid_(grid), pixel_step_(std::max(1, pixel_step)) {
  const Eigen::Isometry3d camera = ego_from_camera(grid, calibration);
  origin_ = camera.translation();
  origin_voxels_ = (origin_ - grid.min) / grid.voxel_size;
  // Past the far corner by a voxel, so every ray leaves the grid before its end.
  const double reach = farthest_corner(grid, origin_) + grid.voxel_size;
  const CameraModel& cam = calibration.camera;
  const std::vector<int> us = sampled_pixels(cam.width, pixel_step_), vs = sampled_pixels(cam.height, pixel_step_);
  ends_.reserve(us.size() * vs.size());
  for (int v : vs)
    for (int u : us) {
      const Eigen::Vector3d direction = camera.linear() * cam.ray(u, v).normalized();
      ends_.push_back((origin_ + reach * direction - grid.min) / grid.voxel_size);
    }
}

int CameraMasker::pixel_step_for(const GridSpec& grid, const Calibration& calibration) {
  const Eigen::Vector3d origin = ego_from_camera(grid, calibration).translation();
  const double focal = std::min(calibration.camera.fx, calibration.camera.fy);
  const double footprint = focal * grid.voxel_size / farthest_corner(grid, origin);
  return std::max(1, static_cast<int>(std::floor(footprint / kCameraRaysPerVoxel)));
}

std::vector<uint8_t> CameraMasker::mask(const std::vector<uint8_t>& occupied) const {
  if (occupied.size() != grid_.voxel_count()) throw Error("mask_camera: the occupancy does not match the grid");
  std::vector<uint8_t> seen(grid_.voxel_count(), 0);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, ends_.size(), 256), [&](const tbb::blocked_range<size_t>& range) {
    for (size_t r = range.begin(); r != range.end(); ++r)
      traverse_voxels(grid_.dims, VoxelSegment{origin_voxels_, ends_[r]}, [&](int i, int j, int k) {
        const size_t v = grid_.linear_index(i, j, k);
        // Rays share voxels near the camera: a relaxed store of the same 1.
        std::atomic_ref<uint8_t>(seen[v]).store(1, std::memory_order_relaxed);
        return occupied[v] == 0;
      });
  });
  return seen;
}

std::vector<uint8_t> occupied_voxels(const GridSpec& grid, const std::vector<uint32_t>& voxels) {
  std::vector<uint8_t> occupied(grid.voxel_count(), 0);
  for (uint32_t v : voxels) occupied.at(v) = 1;
  return occupied;
}

}  // namespace wildocc
