#include "core/grid/grid_remap.h"

#include <cmath>

#include "core/common/error.h"

namespace wildocc {

namespace {
// The affine map from voxel indices of `from` to (fractional) indices of `to`.
Eigen::Affine3d index_map(const GridSpec& from, const GridSpec& to) {
  const Eigen::Isometry3d to_from = to.sensor_to_ego * from.sensor_to_ego.inverse();
  Eigen::Affine3d from_index = Eigen::Affine3d::Identity();
  from_index.linear() *= from.voxel_size;
  from_index.translation() = from.min + Eigen::Vector3d::Constant(0.5 * from.voxel_size);
  Eigen::Affine3d to_index = Eigen::Affine3d::Identity();
  to_index.linear() /= to.voxel_size;
  to_index.translation() = -to.min / to.voxel_size - Eigen::Vector3d::Constant(0.5);
  return to_index * to_from * from_index;  // index → centre → to's ego → index
}
}  // namespace

bool grids_aligned(const GridSpec& a, const GridSpec& b) {
  if (std::abs(a.voxel_size - b.voxel_size) > 1e-9) return false;
  const Eigen::Affine3d m = index_map(a, b);
  // Integer indices must map to integers: an axis permutation with signs and
  // a whole-voxel offset.
  for (int r = 0; r < 3; ++r) {
    if (std::abs(m.translation()(r) - std::round(m.translation()(r))) > 1e-4) return false;
    for (int c = 0; c < 3; ++c) {
      const double v = m.linear()(r, c);
      if (std::abs(v - std::round(v)) > 1e-6) return false;
    }
  }
  return std::abs(std::abs(m.linear().determinant()) - 1.0) < 1e-6;
}

RemapResult remap_grid(const OccupancyGrid& grid, const GridSpec& from, const GridSpec& to) {
  if (grid.dims() != from.dims) throw Error("remap_grid: grid dimensions differ from the source grid");
  RemapResult result{OccupancyGrid(to.dims), 0};
  if (from.same_geometry(to)) {
    result.grid = grid;
    return result;
  }
  if (!grids_aligned(from, to))
    throw Error("the grids " + from.describe() + " and " + to.describe() +
                " do not share voxels (other voxel size or offset): converting would resample");
  const Eigen::Affine3d m = index_map(from, to);
  std::vector<int64_t> target(grid.size(), -1);  // source linear → target linear
  for (size_t v = 0; v < grid.size(); ++v) {
    const auto [i, j, k] = from.unravel(v);
    const Eigen::Vector3d q = m * Eigen::Vector3d(i, j, k);
    const int ti = static_cast<int>(std::lround(q.x())), tj = static_cast<int>(std::lround(q.y())),
              tk = static_cast<int>(std::lround(q.z()));
    if (!to.contains(ti, tj, tk)) {
      const uint8_t l = grid.labels()[v];
      if (l != 0) ++result.occupied_outside;
      continue;
    }
    target[v] = static_cast<int64_t>(to.linear_index(ti, tj, tk));
    result.grid.labels()[static_cast<size_t>(target[v])] = grid.labels()[v];
  }
  for (const auto& [name, mask] : grid.masks()) {
    std::vector<uint8_t> moved(result.grid.size(), 0);
    for (size_t v = 0; v < mask.size(); ++v)
      if (target[v] >= 0) moved[static_cast<size_t>(target[v])] = mask[v];
    result.grid.set_mask(name, std::move(moved));
  }
  return result;
}

}  // namespace wildocc
