#pragma once
// Exact voxel traversal of a segment (Amanatides & Woo, 1987): the voxels of
// a grid a LiDAR ray passes through, in order from its origin, and the one it
// ends in. Header-only so the visitor inlines into hot loops; Eigen only.
//
// Which voxels: those holding a piece of the segment of positive length, in
// the half-open convention of GridSpec (voxel i covers [i·s, (i+1)·s) from
// the grid's min), plus the voxel holding its end point. So a ray lying in a
// voxel boundary plane belongs to the voxels on the plane's upper side, as
// its points do (GridSpec::voxel_of), and a ray through an edge or corner
// steps across it at once, not through a neighbour it only touches.
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <type_traits>

#include "core/grid/grid_spec.h"

namespace wildocc {

// The segment in voxel units (a point p is at (p − min) / voxel_size).
struct VoxelSegment {
  Eigen::Vector3d from, to;
};

inline VoxelSegment to_voxel_units(const GridSpec& g, const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  return {(from - g.min) / g.voxel_size, (to - g.min) / g.voxel_size};
}

namespace detail {
// A visitor may return bool: false stops the walk there (a camera ray at the
// first occupied voxel); one returning void walks the whole segment.
template <class Visit>
bool keep_walking(Visit& visit, int i, int j, int k) {
  if constexpr (std::is_same_v<std::invoke_result_t<Visit&, int, int, int>, bool>) {
    return visit(i, j, k);
  } else {
    visit(i, j, k);
    return true;
  }
}
}  // namespace detail

// Calls visit(i, j, k) for each voxel of a dims[0] × dims[1] × dims[2] grid
// that the segment (voxel units) passes through, from `from` on, the voxel
// holding `to` last when it lies in the grid, until visit returns false.
// Returns how many it visited.
template <class Visit>
size_t traverse_voxels(const VoxelIndex& dims, const VoxelSegment& s, Visit&& visit) {
  const Eigen::Vector3d d = s.to - s.from;
  // Clip to the grid's box [0, dims): t in [t0, t1] of from + t·d.
  double t0 = 0, t1 = 1;
  for (int a = 0; a < 3; ++a) {
    const double lo = 0, hi = dims[a];
    if (d[a] == 0) {
      if (s.from[a] < lo || s.from[a] >= hi) return 0;
      continue;
    }
    double ta = (lo - s.from[a]) / d[a], tb = (hi - s.from[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  const bool end_inside = t1 == 1 && (s.to.array() >= 0).all() &&
                          (s.to.array() < Eigen::Array3d(dims[0], dims[1], dims[2])).all();
  // Outside, or touching the box at one point only (its end aside).
  if (t0 > t1 || (t0 == t1 && !end_inside)) return 0;
  const Eigen::Vector3d start = s.from + t0 * d;
  std::array<int, 3> v{}, step{};
  std::array<double, 3> t_max{}, t_delta{};
  for (int a = 0; a < 3; ++a) {
    v[a] = std::clamp(static_cast<int>(std::floor(start[a])), 0, dims[a] - 1);
    constexpr double kNever = std::numeric_limits<double>::infinity();
    if (d[a] > 0) {
      step[a] = 1, t_delta[a] = 1 / d[a];
      t_max[a] = t0 + (v[a] + 1 - start[a]) / d[a];
    } else if (d[a] < 0) {
      step[a] = -1, t_delta[a] = -1 / d[a];
      t_max[a] = t0 + (v[a] - start[a]) / d[a];
    } else {
      step[a] = 0, t_delta[a] = kNever, t_max[a] = kNever;
    }
  }
  size_t visited = 0;
  for (;;) {
    ++visited;
    if (!detail::keep_walking(visit, v[0], v[1], v[2])) break;
    const double next = std::min({t_max[0], t_max[1], t_max[2]});
    if (next > t1) break;
    if (next == t1) {
      // The end lies on a boundary: it belongs to the voxel above it along
      // each axis the ray crosses upwards there, and to this one along the others.
      if (!end_inside) break;
      bool moved = false;
      for (int a = 0; a < 3; ++a)
        if (t_max[a] == next && step[a] > 0) v[a] += 1, moved = true;
      if (moved && v[0] < dims[0] && v[1] < dims[1] && v[2] < dims[2]) {
        detail::keep_walking(visit, v[0], v[1], v[2]);
        ++visited;
      }
      break;
    }
    for (int a = 0; a < 3; ++a)
      if (t_max[a] == next) v[a] += step[a], t_max[a] += t_delta[a];
    if (v[0] < 0 || v[1] < 0 || v[2] < 0 || v[0] >= dims[0] || v[1] >= dims[1] || v[2] >= dims[2]) break;
  }
  return visited;
}

// The same in metres, for a segment in the grid's (ego) frame.
template <class Visit>
size_t traverse_voxels(const GridSpec& g, const Eigen::Vector3d& from, const Eigen::Vector3d& to, Visit&& visit) {
  return traverse_voxels(g.dims, to_voxel_units(g, from, to), std::forward<Visit>(visit));
}

}  // namespace wildocc
