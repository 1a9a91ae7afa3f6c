#pragma once
// A segment walked through a lattice of cubes, coarse levels first: the
// cubes of `side` cells it crosses, each with the span of the segment it
// holds, so a finer level starts there without clipping again and a coarse
// cube known to hold nothing is passed over at once. Used where most of a
// ray's way is empty (RayIoU's query rays through a grid). The cells are
// those traverse_voxels (voxel_traversal.h) gives: the pieces of positive
// length, the one holding the start; boundaries closer than kLatticeTie
// along the segment are crossed at once (an edge, a corner).
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace wildocc {

inline constexpr double kLatticeTie = 1e-12;

// A segment in cell units, a + t·d for t in [0, 1].
struct LatticeSegment {
  Eigen::Vector3d a, d;
  std::array<int, 3> step;
  LatticeSegment(const Eigen::Vector3d& from, const Eigen::Vector3d& to) : a(from), d(to - from) {
    for (int x = 0; x < 3; ++x) step[x] = d[x] > 0 ? 1 : d[x] < 0 ? -1 : 0;
  }
  // The part inside the box [0, dims): [t0, t1]; false when it misses the box.
  bool clip(const std::array<int, 3>& dims, double& t0, double& t1) const {
    t0 = 0, t1 = 1;
    for (int x = 0; x < 3; ++x) {
      if (step[x] == 0) {
        if (a[x] < 0 || a[x] >= dims[x]) return false;
        continue;
      }
      double ta = -a[x] / d[x], tb = (dims[x] - a[x]) / d[x];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta), t1 = std::min(t1, tb);
    }
    return t0 < t1;
  }
};

// Calls visit(cell, t_in, t_out) for each cube of `side` cells (cube v spans
// cells [v·side, (v + 1)·side)) the segment passes through while t runs from
// t_in to t_out, within the cubes [lo, lo + n), in order, until visit returns
// false. On a boundary a segment going down is already below it.
template <int side, class Visit>
bool walk_lattice(const LatticeSegment& s, const std::array<int, 3>& lo, const std::array<int, 3>& n, double t_in, double t_out,
                  Visit&& visit) {
  int v[3];
  double t_max[3], t_delta[3];
  for (int x = 0; x < 3; ++x) {
    const double p = (s.a[x] + t_in * s.d[x]) / side;
    const int at = t_in > 0 && s.step[x] < 0 ? static_cast<int>(std::ceil(p)) - 1 : static_cast<int>(std::floor(p));
    v[x] = std::clamp(at, lo[x], lo[x] + n[x] - 1);
    t_max[x] = s.step[x] == 0 ? std::numeric_limits<double>::infinity()
                              : ((v[x] + (s.step[x] > 0 ? 1 : 0)) * side - s.a[x]) / s.d[x];
    t_delta[x] = side / std::abs(s.d[x]);
  }
  // Past the start, a boundary the segment meets at t_in itself is crossed
  // already (a rounding may have put its point on the wrong side of it): no
  // piece of the cell before it lies on the way.
  if (t_in > 0) {
    for (int x = 0; x < 3; ++x)
      if (t_max[x] <= t_in + kLatticeTie) v[x] += s.step[x], t_max[x] += t_delta[x];
    if (v[0] < lo[0] || v[1] < lo[1] || v[2] < lo[2] || v[0] >= lo[0] + n[0] || v[1] >= lo[1] + n[1] || v[2] >= lo[2] + n[2])
      return true;
  }
  for (;;) {
    const double next = std::min(std::min(t_max[0], t_max[1]), t_max[2]);
    if (!visit(std::array<int, 3>{v[0], v[1], v[2]}, t_in, std::min(next, t_out))) return false;
    if (next >= t_out - kLatticeTie) return true;
    for (int x = 0; x < 3; ++x) {
      const bool crosses = t_max[x] <= next + kLatticeTie;
      v[x] += crosses ? s.step[x] : 0;
      t_max[x] = crosses ? t_max[x] + t_delta[x] : t_max[x];
    }
    if (v[0] < lo[0] || v[1] < lo[1] || v[2] < lo[2] || v[0] >= lo[0] + n[0] || v[1] >= lo[1] + n[1] || v[2] >= lo[2] + n[2])
      return true;  // out of the box (a rounding's safety)
    t_in = next;
  }
}

}  // namespace wildocc
