#include "core/grid/voxel_geometry.h"

#include <cmath>
#include <limits>

namespace wildocc {

namespace {
// The six faces: neighbour offset and the 4 corner offsets (in voxel units
// from the voxel's min corner), counter-clockwise seen from outside.
struct FaceDef {
  int di, dj, dk;
  std::array<std::array<int, 3>, 4> corners;
};
constexpr FaceDef kFaces[6] = {
    {-1, 0, 0, {{{0, 0, 0}, {0, 0, 1}, {0, 1, 1}, {0, 1, 0}}}},
    {+1, 0, 0, {{{1, 0, 0}, {1, 1, 0}, {1, 1, 1}, {1, 0, 1}}}},
    {0, -1, 0, {{{0, 0, 0}, {1, 0, 0}, {1, 0, 1}, {0, 0, 1}}}},
    {0, +1, 0, {{{0, 1, 0}, {0, 1, 1}, {1, 1, 1}, {1, 1, 0}}}},
    {0, 0, -1, {{{0, 0, 0}, {0, 1, 0}, {1, 1, 0}, {1, 0, 0}}}},
    {0, 0, +1, {{{0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}}}},
};
}  // namespace

VoxelFaces exposed_faces(const OccupancyGrid& grid, const GridSpec& spec, const VoxelFilter& filter) {
  VoxelFaces out;
  const auto& d = spec.dims;
  auto shown = [&](int i, int j, int k) { return grid.contains(i, j, k) && filter.shows(grid.at(i, j, k), i, j, k); };
  for (int i = 0; i < d[0]; ++i)
    for (int j = 0; j < d[1]; ++j)
      for (int k = 0; k < d[2]; ++k) {
        if (!shown(i, j, k)) continue;
        const uint8_t label = grid.at(i, j, k);
        const auto voxel = static_cast<uint32_t>(spec.linear_index(i, j, k));
        for (const FaceDef& f : kFaces) {
          if (shown(i + f.di, j + f.dj, k + f.dk)) continue;
          for (const auto& c : f.corners)
            out.corners.push_back((spec.min + spec.voxel_size * Eigen::Vector3d(i + c[0], j + c[1], k + c[2])).cast<float>());
          out.labels.push_back(label);
          out.voxels.push_back(voxel);
        }
      }
  return out;
}

std::optional<VoxelHit> first_voxel_on_ray(const OccupancyGrid& grid, const GridSpec& spec, const VoxelFilter& filter,
                                           const Eigen::Vector3d& origin, const Eigen::Vector3d& direction_in) {
  if (direction_in.norm() < 1e-12) return std::nullopt;
  const Eigen::Vector3d dir = direction_in.normalized();
  // Enter the grid's box first (slab test).
  const Eigen::Vector3d lo = spec.min, hi = spec.max();
  double t0 = 0, t1 = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (std::abs(dir[a]) < 1e-12) {
      if (origin[a] < lo[a] || origin[a] > hi[a]) return std::nullopt;
      continue;
    }
    double ta = (lo[a] - origin[a]) / dir[a], tb = (hi[a] - origin[a]) / dir[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  if (t0 > t1) return std::nullopt;
  const Eigen::Vector3d entry = origin + dir * (t0 + 1e-9);
  Eigen::Vector3i v = ((entry - lo) / spec.voxel_size).array().floor().cast<int>();
  for (int a = 0; a < 3; ++a) v[a] = std::clamp(v[a], 0, spec.dims[static_cast<size_t>(a)] - 1);
  Eigen::Vector3i step;
  Eigen::Vector3d t_max, t_delta;
  for (int a = 0; a < 3; ++a) {
    step[a] = dir[a] > 0 ? 1 : -1;
    if (std::abs(dir[a]) < 1e-12) {
      t_max[a] = t_delta[a] = std::numeric_limits<double>::infinity();
      continue;
    }
    const double boundary = lo[a] + (v[a] + (dir[a] > 0 ? 1 : 0)) * spec.voxel_size;
    t_max[a] = (boundary - origin[a]) / dir[a];
    t_delta[a] = spec.voxel_size / std::abs(dir[a]);
  }
  double t = t0;
  while (grid.contains(v[0], v[1], v[2])) {
    if (filter.shows(grid.at(v[0], v[1], v[2]), v[0], v[1], v[2])) return VoxelHit{{v[0], v[1], v[2]}, t};
    int axis = 0;
    if (t_max[1] < t_max[axis]) axis = 1;
    if (t_max[2] < t_max[axis]) axis = 2;
    t = t_max[axis];
    t_max[axis] += t_delta[axis];
    v[axis] += step[axis];
  }
  return std::nullopt;
}

}  // namespace wildocc
