#include "core/pipeline/voxelize.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>

namespace wildocc {

namespace {
Eigen::Vector3d vertex(const TriangleMesh& m, uint32_t v) {
  const auto& p = m.vertices[v];
  return {p[0], p[1], p[2]};
}

void mark(std::vector<uint8_t>& occupied, size_t v) {
  std::atomic_ref<uint8_t>(occupied[v]).store(1, std::memory_order_relaxed);
}
bool marked(std::vector<uint8_t>& occupied, size_t v) {
  return std::atomic_ref<uint8_t>(occupied[v]).load(std::memory_order_relaxed) != 0;
}
}  // namespace

MeshIndex::MeshIndex(const TriangleMesh& mesh) : mesh_(mesh) {
  if (mesh_.faces.empty()) return;
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e18), hi = Eigen::Vector2d::Constant(-1e18);
  for (const auto& p : mesh_.vertices) {
    lo = lo.cwiseMin(Eigen::Vector2d(p[0], p[1]));
    hi = hi.cwiseMax(Eigen::Vector2d(p[0], p[1]));
  }
  origin_ = lo;
  nx_ = static_cast<int>((hi.x() - lo.x()) / tile_) + 1;
  ny_ = static_cast<int>((hi.y() - lo.y()) / tile_) + 1;
  tiles_.assign(static_cast<size_t>(nx_) * ny_, {});
  for (uint32_t f = 0; f < mesh_.faces.size(); ++f) {
    const auto& face = mesh_.faces[f];
    const Eigen::Vector3d a = vertex(mesh_, face[0]), b = vertex(mesh_, face[1]), c = vertex(mesh_, face[2]);
    const Eigen::Vector3d centroid = (a + b + c) / 3.0;
    for (const auto* p : {&a, &b, &c}) max_extent_ = std::max(max_extent_, (p->head<2>() - centroid.head<2>()).norm());
    const int tx = std::clamp(static_cast<int>((centroid.x() - origin_.x()) / tile_), 0, nx_ - 1);
    const int ty = std::clamp(static_cast<int>((centroid.y() - origin_.y()) / tile_), 0, ny_ - 1);
    tiles_[static_cast<size_t>(ty) * nx_ + tx].push_back(f);
  }
}

std::vector<uint32_t> MeshIndex::faces_in(const Eigen::Vector2d& lo_in, const Eigen::Vector2d& hi_in) const {
  std::vector<uint32_t> faces;
  if (tiles_.empty()) return faces;
  const Eigen::Vector2d lo = lo_in - Eigen::Vector2d::Constant(max_extent_), hi = hi_in + Eigen::Vector2d::Constant(max_extent_);
  const int x0 = std::max(0, static_cast<int>(std::floor((lo.x() - origin_.x()) / tile_)));
  const int x1 = std::min(nx_ - 1, static_cast<int>(std::floor((hi.x() - origin_.x()) / tile_)));
  const int y0 = std::max(0, static_cast<int>(std::floor((lo.y() - origin_.y()) / tile_)));
  const int y1 = std::min(ny_ - 1, static_cast<int>(std::floor((hi.y() - origin_.y()) / tile_)));
  for (int ty = y0; ty <= y1; ++ty)
    for (int tx = x0; tx <= x1; ++tx) {
      const auto& tile = tiles_[static_cast<size_t>(ty) * nx_ + tx];
      faces.insert(faces.end(), tile.begin(), tile.end());
    }
  return faces;
}

PointTileIndex::PointTileIndex(const std::vector<Eigen::Vector3f>& world_points) {
  if (world_points.empty()) return;
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e18), hi = Eigen::Vector2d::Constant(-1e18);
  for (const auto& p : world_points) {
    lo = lo.cwiseMin(p.head<2>().cast<double>());
    hi = hi.cwiseMax(p.head<2>().cast<double>());
  }
  origin_ = lo;
  nx_ = static_cast<int>((hi.x() - lo.x()) / tile_) + 1;
  ny_ = static_cast<int>((hi.y() - lo.y()) / tile_) + 1;
  const auto tile_of = [&](const Eigen::Vector3f& p) {
    const int tx = std::clamp(static_cast<int>((p.x() - origin_.x()) / tile_), 0, nx_ - 1);
    const int ty = std::clamp(static_cast<int>((p.y() - origin_.y()) / tile_), 0, ny_ - 1);
    return static_cast<size_t>(ty) * static_cast<size_t>(nx_) + static_cast<size_t>(tx);
  };
  // Counting sort by tile: stable, so the order is the input's within a tile.
  tile_begin_.assign(static_cast<size_t>(nx_) * static_cast<size_t>(ny_) + 1, 0);
  for (const auto& p : world_points) ++tile_begin_[tile_of(p) + 1];
  for (size_t t = 1; t < tile_begin_.size(); ++t) tile_begin_[t] += tile_begin_[t - 1];
  points_.resize(world_points.size());
  std::vector<size_t> next(tile_begin_.begin(), tile_begin_.end() - 1);
  for (const auto& p : world_points) points_[next[tile_of(p)]++] = p;
}

void PointTileIndex::mark_voxels(const Eigen::Isometry3d& ego_from_world, const GridSpec& g, std::vector<uint8_t>& occupied) const {
  if (points_.empty()) return;
  const auto [lo, hi] = grid_footprint(ego_from_world, g);
  const int x0 = std::max(0, static_cast<int>(std::floor((lo.x() - origin_.x()) / tile_)));
  const int x1 = std::min(nx_ - 1, static_cast<int>(std::floor((hi.x() - origin_.x()) / tile_)));
  const int y0 = std::max(0, static_cast<int>(std::floor((lo.y() - origin_.y()) / tile_)));
  const int y1 = std::min(ny_ - 1, static_cast<int>(std::floor((hi.y() - origin_.y()) / tile_)));
  if (x0 > x1 || y0 > y1) return;
  tbb::parallel_for(y0, y1 + 1, [&](int ty) {
    const size_t row = static_cast<size_t>(ty) * static_cast<size_t>(nx_);
    for (size_t n = tile_begin_[row + static_cast<size_t>(x0)]; n < tile_begin_[row + static_cast<size_t>(x1) + 1]; ++n)
      if (const auto v = g.voxel_of(ego_from_world * points_[n].cast<double>())) mark(occupied, g.linear_index((*v)[0], (*v)[1], (*v)[2]));
  });
}

namespace {
// The separating-axis test (box normals, triangle normal, 9 edge × box axis)
// on v, the triangle's corners relative to the box centre, and the box of
// half sizes h: closed, or half-open (kHalfOpen). There, touching the box is a
// miss where the touched side is an upper boundary: at +r when the axis has a
// positive component, at -r when it has a negative one (SAT on the boxes
// [c - h, c + h - e] as e -> 0). The closed test sets `touched` when some
// projection meets the box's exactly: only then can the two differ.
template <bool kHalfOpen>
bool overlaps(const Eigen::Vector3d v[3], const Eigen::Vector3d& h, bool& touched) {
  const auto separated = [&](const Eigen::Vector3d& u, double r, double p0, double p1, double p2) -> bool {
    const double lo = std::min({p0, p1, p2}), hi = std::max({p0, p1, p2});
    if constexpr (kHalfOpen) {
      const bool up = (u.x() > 0) | (u.y() > 0) | (u.z() > 0), down = (u.x() < 0) | (u.y() < 0) | (u.z() < 0);
      return (lo > r) | (hi < -r) | (up & (lo >= r)) | (down & (hi <= -r));
    }
    touched |= (lo == r) | (hi == -r);
    return lo > r || hi < -r;
  };
  for (int axis = 0; axis < 3; ++axis)
    if (separated(Eigen::Vector3d::Unit(axis), h[axis], v[0][axis], v[1][axis], v[2][axis])) return false;
  const Eigen::Vector3d e[3] = {v[1] - v[0], v[2] - v[1], v[0] - v[2]};
  // Every corner projects to the same point on the triangle normal.
  const Eigen::Vector3d normal = e[0].cross(e[1]);
  const double on_normal = normal.dot(v[0]);
  if (separated(normal, h.dot(normal.cwiseAbs()), on_normal, on_normal, on_normal)) return false;
  for (const auto& edge : e)
    for (int axis = 0; axis < 3; ++axis) {
      const Eigen::Vector3d sep = Eigen::Vector3d::Unit(axis).cross(edge);
      if (sep.squaredNorm() < 1e-18) continue;
      if (separated(sep, h.dot(sep.cwiseAbs()), sep.dot(v[0]), sep.dot(v[1]), sep.dot(v[2]))) return false;
    }
  return true;
}
}  // namespace

// The closed test first: exact touches are rare, and it skips the signs.
bool triangle_overlaps_box(const Eigen::Vector3d& centre, const Eigen::Vector3d& h,
                           const Eigen::Vector3d& a_in, const Eigen::Vector3d& b_in,
                           const Eigen::Vector3d& c_in) {
  const Eigen::Vector3d v[3] = {a_in - centre, b_in - centre, c_in - centre};
  bool touched = false;
  if (!overlaps<false>(v, h, touched)) return false;
  return !touched || overlaps<true>(v, h, touched);
}

std::pair<Eigen::Vector2d, Eigen::Vector2d> grid_footprint(const Eigen::Isometry3d& ego_from_world, const GridSpec& g) {
  const Eigen::Isometry3d world_from_ego = ego_from_world.inverse();
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e18), hi = Eigen::Vector2d::Constant(-1e18);
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d c((corner & 1) ? g.max().x() : g.min.x(), (corner & 2) ? g.max().y() : g.min.y(),
                            (corner & 4) ? g.max().z() : g.min.z());
    const Eigen::Vector3d w = world_from_ego * c;
    lo = lo.cwiseMin(w.head<2>());
    hi = hi.cwiseMax(w.head<2>());
  }
  return {lo, hi};
}

void voxelize_mesh(const MeshIndex& index, const Eigen::Isometry3d& ego_from_world, const GridSpec& g, VoxelizeMode mode,
                   std::vector<uint8_t>& occupied) {
  occupied.assign(g.voxel_count(), 0);
  const auto [lo, hi] = grid_footprint(ego_from_world, g);
  const std::vector<uint32_t> faces = index.faces_in(lo, hi);
  const TriangleMesh& mesh = index.mesh();
  tbb::parallel_for(size_t{0}, faces.size(), [&](size_t n) {
    const auto& face = mesh.faces[faces[n]];
    const Eigen::Vector3d a = ego_from_world * vertex(mesh, face[0]), b = ego_from_world * vertex(mesh, face[1]),
                          c = ego_from_world * vertex(mesh, face[2]);
    if (mode == VoxelizeMode::Vertices) {
      for (const auto* p : {&a, &b, &c})
        if (auto v = g.voxel_of(*p)) mark(occupied, g.linear_index((*v)[0], (*v)[1], (*v)[2]));
      return;
    }
    // In voxel units from the grid's corner, computed as GridSpec::voxel_of
    // computes them: voxel (i, j, k) is then [i, i+1) × [j, j+1) × [k, k+1)
    // with exact bounds, and a face on a boundary goes where a point there goes.
    const Eigen::Vector3d qa = (a - g.min) / g.voxel_size, qb = (b - g.min) / g.voxel_size,
                          qc = (c - g.min) / g.voxel_size;
    const Eigen::Vector3d lowest = qa.cwiseMin(qb).cwiseMin(qc).array().floor(),
                          highest = qa.cwiseMax(qb).cwiseMax(qc).array().floor();
    // Outside the grid; compared as doubles, so a far face never overflows an int.
    for (int axis = 0; axis < 3; ++axis)
      if (!(highest[axis] >= 0 && lowest[axis] < g.dims[static_cast<size_t>(axis)])) return;
    // Every corner in one voxel: the face is inside it. Most faces of a fine
    // mesh are smaller than a voxel, and this skips their 13-axis test.
    if (lowest == highest) {
      const Eigen::Vector3i v = lowest.cast<int>();
      mark(occupied, g.linear_index(v[0], v[1], v[2]));
      return;
    }
    VoxelIndex first, last;
    for (int axis = 0; axis < 3; ++axis) {
      const auto s = static_cast<size_t>(axis);
      first[s] = static_cast<int>(std::max(lowest[axis], 0.0));
      last[s] = static_cast<int>(std::min(highest[axis], static_cast<double>(g.dims[s] - 1)));
    }
    // A voxel some other face marked already needs no test: the voxels are a
    // union of the faces', whichever face or thread came first, and a surface
    // voxel holds a dozen faces of the fine mesh (world 101, 400 scans:
    // voxelize 7.1–7.2 → 4.1–4.2 s, the same files).
    const Eigen::Vector3d half = Eigen::Vector3d::Constant(0.5);
    for (int i = first[0]; i <= last[0]; ++i)
      for (int j = first[1]; j <= last[1]; ++j)
        for (int k = first[2]; k <= last[2]; ++k) {
          const size_t v = g.linear_index(i, j, k);
          if (!marked(occupied, v) &&
              triangle_overlaps_box(Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5), half, qa, qb, qc))
            mark(occupied, v);
        }
  });
}

}  // namespace wildocc
