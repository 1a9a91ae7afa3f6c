#include "core/grid/voxel_geometry.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/common/error.h"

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
  return exposed_faces(grid, spec, filter, {0, 0, 0}, spec.dims);
}

VoxelFaces exposed_faces(const OccupancyGrid& grid, const GridSpec& spec, const VoxelFilter& filter,
                         const VoxelIndex& lo, const VoxelIndex& hi) {
  VoxelFaces out;
  auto shown = [&](int i, int j, int k) { return grid.contains(i, j, k) && filter.shows(grid.at(i, j, k), i, j, k); };
  for (int i = lo[0]; i < hi[0]; ++i)
    for (int j = lo[1]; j < hi[1]; ++j)
      for (int k = lo[2]; k < hi[2]; ++k) {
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
  out.voxel_faces = out.face_count();
  return out;
}

namespace {
// The faces of one direction in one slice of the box, as a mask over the
// slice's two in-plane axes (u outer, v inner): the label, or -1 for none.
struct SliceMask {
  int normal, u, v;  // axes
  int nu, nv;
  std::vector<int> cells;
  int& at(int x, int y) { return cells[static_cast<size_t>(x) * nv + y]; }
};

// The widest run along v from (x, y), then as many rows along u as match it.
std::pair<int, int> grow_rectangle(SliceMask& mask, int x, int y) {
  const int label = mask.at(x, y);
  int h = 1;
  while (y + h < mask.nv && mask.at(x, y + h) == label) ++h;
  int w = 1;
  for (; x + w < mask.nu; ++w) {
    bool row_matches = true;
    for (int n = 0; n < h && row_matches; ++n) row_matches = mask.at(x + w, y + n) == label;
    if (!row_matches) break;
  }
  for (int a = 0; a < w; ++a)
    for (int n = 0; n < h; ++n) mask.at(x + a, y + n) = -1;
  return {w, h};
}
}  // namespace

VoxelFaces merged_faces(const OccupancyGrid& grid, const GridSpec& spec, const VoxelFilter& filter,
                        const VoxelIndex& lo, const VoxelIndex& hi) {
  VoxelFaces out;
  auto shown = [&](const VoxelIndex& p) {
    return grid.contains(p[0], p[1], p[2]) && filter.shows(grid.at(p[0], p[1], p[2]), p[0], p[1], p[2]);
  };
  for (const FaceDef& f : kFaces) {
    const VoxelIndex step{f.di, f.dj, f.dk};
    SliceMask mask;
    mask.normal = f.di ? 0 : f.dj ? 1 : 2;
    mask.u = mask.normal == 0 ? 1 : 0;
    mask.v = mask.normal == 2 ? 1 : 2;
    mask.nu = hi[mask.u] - lo[mask.u];
    mask.nv = hi[mask.v] - lo[mask.v];
    if (mask.nu <= 0 || mask.nv <= 0) continue;
    mask.cells.assign(static_cast<size_t>(mask.nu) * mask.nv, -1);
    for (int t = lo[mask.normal]; t < hi[mask.normal]; ++t) {
      auto voxel_at = [&](int x, int y) {
        VoxelIndex p;
        p[mask.normal] = t;
        p[mask.u] = lo[mask.u] + x;
        p[mask.v] = lo[mask.v] + y;
        return p;
      };
      for (int x = 0; x < mask.nu; ++x)
        for (int y = 0; y < mask.nv; ++y) {
          const VoxelIndex p = voxel_at(x, y);
          const VoxelIndex n{p[0] + step[0], p[1] + step[1], p[2] + step[2]};
          mask.at(x, y) = shown(p) && !shown(n) ? grid.at(p[0], p[1], p[2]) : -1;
        }
      for (int x = 0; x < mask.nu; ++x)
        for (int y = 0; y < mask.nv; ++y) {
          const int label = mask.at(x, y);
          if (label < 0) continue;
          const auto [w, h] = grow_rectangle(mask, x, y);
          const VoxelIndex p = voxel_at(x, y);
          Eigen::Vector3d size(1, 1, 1);
          size[mask.u] = w;
          size[mask.v] = h;
          for (const auto& c : f.corners) {
            const Eigen::Vector3d corner(p[0] + c[0] * size[0], p[1] + c[1] * size[1], p[2] + c[2] * size[2]);
            out.corners.push_back((spec.min + spec.voxel_size * corner).cast<float>());
          }
          out.labels.push_back(static_cast<uint8_t>(label));
          out.voxels.push_back(static_cast<uint32_t>(spec.linear_index(p[0], p[1], p[2])));
          out.voxel_faces += static_cast<size_t>(w) * h;
        }
    }
  }
  return out;
}

void ChunkedFaces::clear() {
  grid_ = {};
  chunk_dims_ = {0, 0, 0};
  chunks_.clear();
  faces_ = voxel_faces_ = 0;
}

void ChunkedFaces::reset(const OccupancyGrid& grid, const GridSpec& spec, const VoxelFilter& filter) {
  if (grid.dims() != spec.dims) throw Error("grid and spec dims differ");
  grid_ = grid;
  spec_ = spec;
  filter_ = filter;
  for (int a = 0; a < 3; ++a) chunk_dims_[a] = (spec.dims[a] + chunk_ - 1) / chunk_;
  chunks_.assign(static_cast<size_t>(chunk_dims_[0]) * chunk_dims_[1] * chunk_dims_[2], {});
  std::vector<size_t> all(chunks_.size());
  for (size_t c = 0; c < all.size(); ++c) all[c] = c;
  rebuild(all);
}

size_t ChunkedFaces::chunk_of(int i, int j, int k) const {
  return (static_cast<size_t>(i / chunk_) * chunk_dims_[1] + j / chunk_) * chunk_dims_[2] + k / chunk_;
}

std::pair<VoxelIndex, VoxelIndex> ChunkedFaces::chunk_box(size_t c) const {
  const int ck = static_cast<int>(c % chunk_dims_[2]);
  const int cj = static_cast<int>(c / chunk_dims_[2] % chunk_dims_[1]);
  const int ci = static_cast<int>(c / chunk_dims_[2] / chunk_dims_[1]);
  const VoxelIndex lo{ci * chunk_, cj * chunk_, ck * chunk_};
  VoxelIndex hi;
  for (int a = 0; a < 3; ++a) hi[a] = std::min(lo[a] + chunk_, spec_.dims[a]);
  return {lo, hi};
}

void ChunkedFaces::rebuild(const std::vector<size_t>& chunks) {
  // Chunks are independent, each written by one task: the result does not
  // depend on the schedule. A full reset of a dense grid halves on 2 cores.
  tbb::parallel_for(size_t(0), chunks.size(), [&](size_t n) {
    const auto [lo, hi] = chunk_box(chunks[n]);
    chunks_[chunks[n]] = merging_ == FaceMerging::Greedy ? merged_faces(grid_, spec_, filter_, lo, hi)
                                                         : exposed_faces(grid_, spec_, filter_, lo, hi);
  });
  faces_ = voxel_faces_ = 0;
  for (const VoxelFaces& f : chunks_) {
    faces_ += f.face_count();
    voxel_faces_ += f.voxel_faces;
  }
}

ChunkedFaces::Update ChunkedFaces::update(const OccupancyGrid& grid) {
  if (grid.dims() != grid_.dims()) throw Error("the grid's dims changed since the chunks were built");
  std::vector<uint8_t> changed(chunks_.size(), 0), rebuilt(chunks_.size(), 0);
  const auto& now = grid.labels();
  auto& before = grid_.labels();
  const int nj = spec_.dims[1], nk = spec_.dims[2];
  for (auto at = std::mismatch(now.begin(), now.end(), before.begin()); at.first != now.end();
       at = std::mismatch(at.first + 1, now.end(), at.second + 1)) {
    const auto v = static_cast<size_t>(at.first - now.begin());
    *at.second = *at.first;
    const int k = static_cast<int>(v % nk), j = static_cast<int>(v / nk % nj),
              i = static_cast<int>(v / nk / nj);
    const size_t c = chunk_of(i, j, k);
    changed[c] = rebuilt[c] = 1;
    // The voxel's six faces are shared with its neighbours: one across a
    // chunk border changes that chunk's faces too.
    const VoxelIndex v3{i, j, k};
    for (int a = 0; a < 3; ++a) {
      for (int step : {-1, +1}) {
        VoxelIndex n = v3;
        n[a] += step;
        if (n[a] < 0 || n[a] >= spec_.dims[a] || n[a] / chunk_ == v3[a] / chunk_) continue;
        rebuilt[chunk_of(n[0], n[1], n[2])] = 1;
      }
    }
  }
  Update out;
  for (size_t c = 0; c < chunks_.size(); ++c) {
    if (changed[c]) out.changed.push_back(c);
    if (rebuilt[c]) out.rebuilt.push_back(c);
  }
  rebuild(out.rebuilt);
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
