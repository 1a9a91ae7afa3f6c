#include "core/editing/voxel_selection.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <mutex>

#include "core/ontology/ontology.h"

namespace wildocc {

std::vector<uint32_t> select_sphere(const GridSpec& spec, const Eigen::Vector3d& center, double radius_voxels) {
  std::vector<uint32_t> out;
  const Eigen::Vector3d c = (center - spec.min) / spec.voxel_size - Eigen::Vector3d::Constant(0.5);  // in voxel units
  const int r = static_cast<int>(std::ceil(radius_voxels));
  const double r2 = radius_voxels * radius_voxels;
  const int ci = static_cast<int>(std::lround(c.x())), cj = static_cast<int>(std::lround(c.y())),
            ck = static_cast<int>(std::lround(c.z()));
  for (int i = ci - r; i <= ci + r; ++i)
    for (int j = cj - r; j <= cj + r; ++j)
      for (int k = ck - r; k <= ck + r; ++k)
        if (spec.contains(i, j, k) && (Eigen::Vector3d(i, j, k) - c).squaredNorm() <= r2)
          out.push_back(static_cast<uint32_t>(spec.linear_index(i, j, k)));
  return out;
}

std::vector<uint32_t> select_box(const GridSpec& spec, VoxelIndex lo, VoxelIndex hi) {
  for (size_t a = 0; a < 3; ++a) {
    if (lo[a] > hi[a]) std::swap(lo[a], hi[a]);
    lo[a] = std::max(lo[a], 0);
    hi[a] = std::min(hi[a], spec.dims[a] - 1);
  }
  std::vector<uint32_t> out;
  for (int i = lo[0]; i <= hi[0]; ++i)
    for (int j = lo[1]; j <= hi[1]; ++j)
      for (int k = lo[2]; k <= hi[2]; ++k) out.push_back(static_cast<uint32_t>(spec.linear_index(i, j, k)));
  return out;
}

std::vector<uint32_t> flood_fill(const OccupancyGrid& grid, const GridSpec& spec, const VoxelIndex& seed,
                                 const VoxelFilter& view) {
  std::vector<uint32_t> out;
  if (!spec.contains(seed[0], seed[1], seed[2])) return out;
  const uint8_t label = grid.at(seed[0], seed[1], seed[2]);
  std::vector<uint8_t> seen(grid.size(), 0);
  std::vector<VoxelIndex> stack{seed};
  seen[spec.linear_index(seed[0], seed[1], seed[2])] = 1;
  const int steps[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  while (!stack.empty()) {
    const VoxelIndex v = stack.back();
    stack.pop_back();
    out.push_back(static_cast<uint32_t>(spec.linear_index(v[0], v[1], v[2])));
    for (const auto& s : steps) {
      const VoxelIndex n{v[0] + s[0], v[1] + s[1], v[2] + s[2]};
      if (!spec.contains(n[0], n[1], n[2]) || !view.in_box(n[0], n[1], n[2])) continue;
      const size_t linear = spec.linear_index(n[0], n[1], n[2]);
      if (seen[linear] || grid.labels()[linear] != label) continue;
      seen[linear] = 1;
      stack.push_back(n);
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<uint32_t> select_column(const OccupancyGrid& grid, const GridSpec& spec, int i, int j, bool whole) {
  std::vector<uint32_t> out;
  if (!spec.contains(i, j, 0)) return out;
  int lo = 0, hi = spec.dims[2] - 1;
  if (!whole) {
    lo = spec.dims[2];
    hi = -1;
    for (int k = 0; k < spec.dims[2]; ++k)
      if (const uint8_t l = grid.at(i, j, k); l != kEmpty && l != kIgnore) {
        lo = std::min(lo, k);
        hi = std::max(hi, k);
      }
  }
  for (int k = lo; k <= hi; ++k) out.push_back(static_cast<uint32_t>(spec.linear_index(i, j, k)));
  return out;
}

std::optional<VoxelIndex> voxel_before_hit(const OccupancyGrid& grid, const GridSpec& spec, const VoxelFilter& filter,
                                           const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) {
  const auto hit = first_voxel_on_ray(grid, spec, filter, origin, direction);
  if (!hit) return std::nullopt;
  // Step back a tenth of a voxel from where the ray entered the hit voxel.
  const Eigen::Vector3d entry = origin + direction.normalized() * (hit->distance - 0.1 * spec.voxel_size);
  auto before = spec.voxel_of(entry);
  if (!before || *before == hit->voxel) return std::nullopt;
  return before;
}

std::optional<Eigen::Vector2d> ScreenCamera::project(const Eigen::Vector3d& p) const {
  const Eigen::Vector4d clip = ego_to_clip * p.homogeneous();
  if (clip.w() <= 1e-9) return std::nullopt;
  const double x = clip.x() / clip.w(), y = clip.y() / clip.w();
  return Eigen::Vector2d((x + 1) * 0.5 * width, (1 - y) * 0.5 * height);
}

bool polygon_contains(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& q) {
  bool inside = false;  // even-odd rule
  for (size_t a = 0, b = polygon.size() - 1; a < polygon.size(); b = a++) {
    const auto &pa = polygon[a], &pb = polygon[b];
    if ((pa.y() > q.y()) != (pb.y() > q.y()) && q.x() < (pb.x() - pa.x()) * (q.y() - pa.y()) / (pb.y() - pa.y()) + pa.x())
      inside = !inside;
  }
  return inside;
}

std::vector<uint32_t> select_in_polygon(const OccupancyGrid& grid, const GridSpec& spec, const VoxelFilter& filter,
                                        const ScreenCamera& camera, const std::vector<Eigen::Vector2d>& polygon,
                                        bool front_only) {
  std::vector<uint32_t> out;
  if (polygon.size() < 3) return out;
  std::mutex mutex;
  tbb::parallel_for(0, spec.dims[0], [&](int i) {
    std::vector<uint32_t> local;
    for (int j = 0; j < spec.dims[1]; ++j)
      for (int k = 0; k < spec.dims[2]; ++k) {
        if (!filter.shows(grid.at(i, j, k), i, j, k)) continue;
        const Eigen::Vector3d c = spec.center(i, j, k);
        const auto pixel = camera.project(c);
        if (!pixel || !polygon_contains(polygon, *pixel)) continue;
        if (front_only) {
          const auto hit = first_voxel_on_ray(grid, spec, filter, camera.eye, c - camera.eye);
          if (!hit || hit->voxel != VoxelIndex{i, j, k}) continue;
        }
        local.push_back(static_cast<uint32_t>(spec.linear_index(i, j, k)));
      }
    std::lock_guard lock(mutex);
    out.insert(out.end(), local.begin(), local.end());
  });
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace wildocc
