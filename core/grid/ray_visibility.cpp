#include "core/grid/ray_visibility.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cmath>
#include <limits>

#include "core/common/error.h"
#include "core/grid/voxel_traversal.h"

namespace wildocc {

namespace {
// Blocks of 8 × 8 × 8 cells: 512 bits, 8 words, one cache line (16³ were
// slower: 1.5 against 1.1 µs a ray, world 101, 80 scans).
constexpr int kBlockBits = 3;
constexpr int kBlockSide = 1 << kBlockBits;
constexpr int kBlockMask = kBlockSide - 1;
constexpr size_t kBlockWords = size_t{1} << (3 * kBlockBits - 6);
// The word and bit of cell (i, j, k) of a block (each in [0, side)).
inline size_t word_of(int i, int j, int k) { return static_cast<size_t>(i | (j << kBlockBits) | (k << (2 * kBlockBits))) >> 6; }
inline uint64_t bit_of(int i, int j, int k) { return uint64_t{1} << ((i | (j << kBlockBits) | (k << (2 * kBlockBits))) & 63); }
// A block's state: none kept there, kept and open (while rays are added),
// every cell traversed; after finish(), open ones are empty or partial.
constexpr uint8_t kNone = 0, kOpen = 1, kFull = 2, kEmpty = 3, kPartial = 4;
// The dense table of blocks over the grids' bounding box: 4 bytes a block
// (0.5 m³ at 0.1 m cells), 1 GiB at most, about a 4 km × 4 km × 30 m window.
constexpr size_t kMaxBlockTable = size_t(1) << 28;

// Calls at(i, j, k, world centre) for every voxel of the grid placed by world_from_ego.
template <class At>
void for_each_centre(const GridSpec& grid, const Eigen::Isometry3d& world_from_ego, int i, At&& at) {
  const Eigen::Matrix3d step = world_from_ego.linear() * grid.voxel_size;
  const Eigen::Vector3d row = world_from_ego * grid.center(i, 0, 0);
  for (int j = 0; j < grid.dims[1]; ++j) {
    const Eigen::Vector3d column = row + step.col(1) * j;
    for (int k = 0; k < grid.dims[2]; ++k) at(i, j, k, Eigen::Vector3d(column + step.col(2) * k));
  }
}
}  // namespace

WorldVisibility::WorldVisibility(const GridSpec& grid, const std::vector<Eigen::Isometry3d>& world_from_ego, double cell)
    : cell_(cell) {
  if (!(cell > 0) || !std::isfinite(cell)) throw Error("visibility: the cell size must be positive");
  if (world_from_ego.empty()) return;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const auto& pose : world_from_ego)
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector3d c((corner & 1) ? grid.max().x() : grid.min.x(), (corner & 2) ? grid.max().y() : grid.min.y(),
                              (corner & 4) ? grid.max().z() : grid.min.z());
      const Eigen::Vector3d w = pose * c;
      lo = lo.cwiseMin(w);
      hi = hi.cwiseMax(w);
    }
  // Blocks aligned to multiples of their side in the world, a block of room
  // on each side (a centre never lies on the box's surface).
  const double block = cell * kBlockSide;
  size_t table = 1;
  for (int a = 0; a < 3; ++a) {
    const double first = std::floor(lo[a] / block) - 1, last = std::floor(hi[a] / block) + 1;
    const double count = last - first + 1;
    if (!(count > 0) || count * kBlockSide > std::numeric_limits<int>::max() / 2)
      throw Error("visibility: the window's grids span too far for cells of " + std::to_string(cell) + " m");
    origin_[a] = first * block;
    block_dims_[static_cast<size_t>(a)] = static_cast<int>(count);
    cells_[static_cast<size_t>(a)] = static_cast<int>(count) * kBlockSide;
    table *= static_cast<size_t>(count);
  }
  if (table > kMaxBlockTable) throw Error("visibility: the window's grids span too far for cells of " + std::to_string(cell) + " m");
  // Which blocks hold a voxel centre of some grid: a flag each, set from
  // several threads (every writer stores the same 1).
  std::vector<uint8_t> needed(table, 0);
  const Eigen::Vector3d inverse_block = Eigen::Vector3d::Constant(1.0 / block);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, world_from_ego.size() * static_cast<size_t>(grid.dims[0])),
                    [&](const tbb::blocked_range<size_t>& r) {
                      for (size_t n = r.begin(); n != r.end(); ++n) {
                        const size_t g = n / static_cast<size_t>(grid.dims[0]);
                        const int i = static_cast<int>(n % static_cast<size_t>(grid.dims[0]));
                        for_each_centre(grid, world_from_ego[g], i, [&](int, int, int, const Eigen::Vector3d& w) {
                          const Eigen::Vector3d b = ((w - origin_).array() * inverse_block.array()).floor();
                          const size_t index = (static_cast<size_t>(b.x()) * static_cast<size_t>(block_dims_[1]) +
                                                static_cast<size_t>(b.y())) * static_cast<size_t>(block_dims_[2]) +
                                               static_cast<size_t>(b.z());
                          std::atomic_ref<uint8_t>(needed[index]).store(1, std::memory_order_relaxed);
                        });
                      }
                    });
  block_table_.assign(table, 0);
  for (size_t b = 0; b < table; ++b)
    if (needed[b]) block_table_[b] = static_cast<uint32_t>(++blocks_);
  for (uint8_t& state : needed) state = state ? kOpen : kNone;
  block_state_ = std::move(needed);
  words_ = std::make_unique<uint64_t[]>(blocks_ * kBlockWords);  // zeroed
}

WorldVisibility::~WorldVisibility() = default;

namespace {
// A segment in cell units, a + t·d for t in [0, 1], walked by both levels of
// WorldVisibility::add. Its own DDA rather than traverse_voxels twice: the
// blocks' level hands each block the span of t it holds, so the cells' level
// starts there with no clipping of its own. 0.85 against 0.95 µs a ray (world
// 101, 400 scans, one thread); bricks of 4³ cells as a third level halved the
// cell steps but cost more in their setup (0.86 µs), and fetching the open
// blocks' words ahead of the walk lost too (1.12 µs).
// Boundaries closer than this along a ray (its t, from 0 to 1) are crossed
// at once: t summed step by step drifts by an ulp or so, and a ray through an
// edge or a corner would otherwise step one axis before the other, or a ray
// ending on a boundary one cell past it (test_masks' rays through corners).
constexpr double kTie = 1e-12;

struct CellRay {
  Eigen::Vector3d a, b, d;
  std::array<int, 3> step;
  CellRay(const Eigen::Vector3d& from, const Eigen::Vector3d& to) : a(from), b(to), d(to - from) {
    for (int x = 0; x < 3; ++x) step[x] = d[x] > 0 ? 1 : d[x] < 0 ? -1 : 0;
  }
  // The index along axis x (lattice of `side` cells) of the piece of the ray
  // just after t: on a boundary a ray going down is already below it; at its
  // start it is where its point is (as traverse_voxels takes it).
  int index_after(double t, int x, double side) const {
    const double p = (a[x] + t * d[x]) / side;
    return t > 0 && step[x] < 0 ? static_cast<int>(std::ceil(p)) - 1 : static_cast<int>(std::floor(p));
  }
  // The t at which the ray leaves lattice cell v along axis x (inf when it never does).
  double leaves(int v, int x, double side) const {
    if (step[x] == 0) return std::numeric_limits<double>::infinity();
    return ((v + (step[x] > 0 ? 1 : 0)) * side - a[x]) / d[x];
  }
};

// Steps v to the next lattice cell along every axis whose boundary comes at
// t_next (an edge or a corner: all at once, as traverse_voxels does).
inline void step_to(double t_next, const CellRay& r, double side, std::array<int, 3>& v, std::array<double, 3>& t_max) {
  for (int x = 0; x < 3; ++x)
    if (t_max[x] <= t_next + kTie) v[x] += r.step[x], t_max[x] += side / std::abs(r.d[x]);
}
}  // namespace

size_t WorldVisibility::add(const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  if (blocks_ == 0) return 0;
  // Two levels: the blocks the segment crosses, then its cells in each block
  // kept that is not yet full. Near the sensors most blocks soon are: every
  // cell in them traversed, nothing left for a ray to add (a union: the cells
  // marked do not depend on which rays came first). The cells are those
  // traverse_voxels gives at the cells' resolution (test_masks compares them).
  const CellRay r((from - origin_) / cell_, (to - origin_) / cell_);
  // Clip to the table's box.
  double t0 = 0, t1 = 1;
  for (int x = 0; x < 3; ++x) {
    const double hi = cells_[static_cast<size_t>(x)];
    if (r.step[x] == 0) {
      if (r.a[x] < 0 || r.a[x] >= hi) return 0;
      continue;
    }
    double ta = -r.a[x] / r.d[x], tb = (hi - r.a[x]) / r.d[x];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta), t1 = std::min(t1, tb);
  }
  const bool end_inside = t1 == 1 && (r.b.array() >= 0).all() &&
                          (r.b.array() < Eigen::Array3d(cells_[0], cells_[1], cells_[2])).all();
  if (t0 > t1 || (t0 == t1 && !end_inside)) return 0;
  std::array<int, 3> end_cell{}, end_block{};
  for (int x = 0; x < 3; ++x) end_cell[x] = static_cast<int>(std::floor(r.b[x])), end_block[x] = end_cell[x] >> kBlockBits;

  size_t stepped = 0;
  const double side = kBlockSide;
  // Marks the ray's cells in block `v` while t runs from t_in to t_out (and
  // its end cell when the block holds it).
  const auto walk_block = [&](const std::array<int, 3>& v, double t_in, double t_out) {
    const size_t index = (static_cast<size_t>(v[0]) * static_cast<size_t>(block_dims_[1]) + static_cast<size_t>(v[1])) *
                             static_cast<size_t>(block_dims_[2]) + static_cast<size_t>(v[2]);
    // The state table is small enough to stay in cache; the block's own words are not.
    std::atomic_ref<uint8_t> state(block_state_[index]);
    if (state.load(std::memory_order_relaxed) != kOpen) return;
    uint64_t* words = &words_[(block_table_[index] - 1) * kBlockWords];
    const auto mark = [&](int i, int j, int k) {
      std::atomic_ref<uint64_t> word(words[word_of(i, j, k)]);
      const uint64_t bit = bit_of(i, j, k);
      // Read before writing: most cells are crossed by many rays.
      if (!(word.load(std::memory_order_relaxed) & bit)) word.fetch_or(bit, std::memory_order_relaxed);
    };
    const std::array<int, 3> corner{v[0] * kBlockSide, v[1] * kBlockSide, v[2] * kBlockSide};
    if (t_in < t_out || t_in == 0) {
      // In the block's own cells, in scalars: the step below is the hot loop
      // (50 a ray on a 400-scan window), written without branches on the axis.
      int c[3];
      double t_max[3];
      for (int x = 0; x < 3; ++x) {
        c[x] = std::clamp(r.index_after(t_in, x, 1.0), corner[x], corner[x] + kBlockMask);
        t_max[x] = r.leaves(c[x], x, 1.0);
        c[x] -= corner[x];
      }
      int i = c[0], j = c[1], k = c[2];
      double tx = t_max[0], ty = t_max[1], tz = t_max[2];
      const int si = r.step[0], sj = r.step[1], sk = r.step[2];
      const double dx = 1 / std::abs(r.d[0]), dy = 1 / std::abs(r.d[1]), dz = 1 / std::abs(r.d[2]);
      for (;;) {
        mark(i, j, k);
        ++stepped;
        const double next = std::min(std::min(tx, ty), tz);
        if (next >= t_out - kTie) break;
        const bool bx = tx <= next + kTie, by = ty <= next + kTie, bz = tz <= next + kTie;
        i += bx ? si : 0, j += by ? sj : 0, k += bz ? sk : 0;
        tx = bx ? tx + dx : tx, ty = by ? ty + dy : ty, tz = bz ? tz + dz : tz;
        if ((i | j | k) & ~kBlockMask) break;  // out of the block (a rounding's safety)
      }
    }
    // The end point's cell (half-open: the one its point lies in; the walk
    // leaves it out when the end lies on a boundary, and it may lie in the
    // block above).
    if (end_inside && end_block == v) mark(end_cell[0] & kBlockMask, end_cell[1] & kBlockMask, end_cell[2] & kBlockMask);
    uint64_t all = ~uint64_t{0};
    for (size_t w = 0; w < kBlockWords; ++w) all &= std::atomic_ref<uint64_t>(words[w]).load(std::memory_order_relaxed);
    if (all == ~uint64_t{0}) state.store(kFull, std::memory_order_relaxed);
  };

  std::array<int, 3> v{};
  std::array<double, 3> t_max{};
  for (int x = 0; x < 3; ++x) {
    v[x] = std::clamp(r.index_after(t0, x, side), 0, block_dims_[static_cast<size_t>(x)] - 1);
    t_max[x] = r.leaves(v[x], x, side);
  }
  double t_in = t0;
  for (;;) {
    const double next = std::min({t_max[0], t_max[1], t_max[2]});
    walk_block(v, t_in, std::min(next, t1));
    if (next >= t1 - kTie) {
      if (end_inside && end_block != v) walk_block(end_block, 1, 1);  // an end on a block's face
      break;
    }
    step_to(next, r, side, v, t_max);
    t_in = next;
    if (v[0] < 0 || v[1] < 0 || v[2] < 0 || v[0] >= block_dims_[0] || v[1] >= block_dims_[1] || v[2] >= block_dims_[2]) break;
  }
  return stepped;
}

void WorldVisibility::finish() {
  tbb::parallel_for(tbb::blocked_range<size_t>(0, block_state_.size()), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t index = r.begin(); index != r.end(); ++index) {
      if (block_state_[index] == kNone) continue;
      const uint64_t* words = &words_[(block_table_[index] - 1) * kBlockWords];
      uint64_t all = ~uint64_t{0}, any = 0;
      for (size_t w = 0; w < kBlockWords; ++w) all &= words[w], any |= words[w];
      block_state_[index] = all == ~uint64_t{0} ? kFull : any ? kPartial : kEmpty;
    }
  });
  // Over each block and its 26 neighbours (a voxel's box reaches at most one
  // block beyond its centre's): all full (bit 0), some traversed (bit 1).
  // Separable: along z, then y, then x; outside the table is neither.
  std::vector<uint8_t> flags(block_state_.size()), next(block_state_.size());
  for (size_t b = 0; b < flags.size(); ++b)
    flags[b] = static_cast<uint8_t>((block_state_[b] == kFull ? 1 : 0) | (block_state_[b] == kFull || block_state_[b] == kPartial ? 2 : 0));
  const size_t strides[3] = {static_cast<size_t>(block_dims_[1]) * static_cast<size_t>(block_dims_[2]),
                             static_cast<size_t>(block_dims_[2]), 1};
  for (int axis = 2; axis >= 0; --axis) {
    const size_t stride = strides[axis], extent = static_cast<size_t>(block_dims_[static_cast<size_t>(axis)]);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, flags.size()), [&](const tbb::blocked_range<size_t>& r) {
      for (size_t b = r.begin(); b != r.end(); ++b) {
        const size_t at = (b / stride) % extent;
        const uint8_t before = at > 0 ? flags[b - stride] : 0, after = at + 1 < extent ? flags[b + stride] : 0;
        next[b] = static_cast<uint8_t>((before & flags[b] & after & 1) | ((before | flags[b] | after) & 2));
      }
    });
    flags.swap(next);
  }
  neighbourhood_ = std::move(flags);
  finished_ = true;
}

std::vector<uint8_t> WorldVisibility::mask(const GridSpec& grid, const Eigen::Isometry3d& world_from_ego, int samples) const {
  if (!finished_) throw Error("visibility: mask() before finish()");
  std::vector<uint8_t> mask(grid.voxel_count(), 0);
  if (blocks_ == 0) return mask;
  // In cell units of the world grid: the samples' offsets from a voxel's
  // centre, and the half-extent of a voxel's bounding box.
  std::vector<Eigen::Vector3d> offsets;
  const Eigen::Matrix3d axes = world_from_ego.linear() * (grid.voxel_size / cell_);
  const auto at = [&](int m) { return (m + 0.5) / samples - 0.5; };
  for (int a = 0; a < samples; ++a)
    for (int b = 0; b < samples; ++b)
      for (int c = 0; c < samples; ++c) offsets.push_back(axes * Eigen::Vector3d(at(a), at(b), at(c)));
  const Eigen::Vector3d reach = 0.5 * axes.cwiseAbs().rowwise().sum();
  const auto index_of = [&](int bx, int by, int bz) {
    return (static_cast<size_t>(bx) * static_cast<size_t>(block_dims_[1]) + static_cast<size_t>(by)) *
               static_cast<size_t>(block_dims_[2]) + static_cast<size_t>(bz);
  };
  const auto sample = [&](const Eigen::Vector3d& u) {
    const Eigen::Vector3d f = u.array().floor();
    const int i = static_cast<int>(f.x()), j = static_cast<int>(f.y()), k = static_cast<int>(f.z());
    const size_t index = index_of(i >> kBlockBits, j >> kBlockBits, k >> kBlockBits);
    const uint8_t state = block_state_[index];
    if (state == kFull) return true;
    if (state != kPartial) return false;
    const int x = i & kBlockMask, y = j & kBlockMask, z = k & kBlockMask;
    return (words_[(block_table_[index] - 1) * kBlockWords + word_of(x, y, z)] & bit_of(x, y, z)) != 0;
  };
  const Eigen::Vector3d inverse_cell = Eigen::Vector3d::Constant(1.0 / cell_);
  tbb::parallel_for(0, grid.dims[0], [&](int i) {
    for_each_centre(grid, world_from_ego, i, [&](int i_, int j, int k, const Eigen::Vector3d& w) {
      const Eigen::Vector3d u = (w - origin_).cwiseProduct(inverse_cell);
      // Decided by the centre's block and its neighbours, most voxels are.
      const uint8_t around = neighbourhood_[index_of(static_cast<int>(u.x()) >> kBlockBits, static_cast<int>(u.y()) >> kBlockBits,
                                                     static_cast<int>(u.z()) >> kBlockBits)];
      if (around & 1) {
        mask[grid.linear_index(i_, j, k)] = 1;
        return;
      }
      if (!(around & 2)) return;
      // The blocks the voxel's box meets (one or two along each axis; every
      // voxel centre lies in a kept block, and a block of room surrounds them):
      // all full, observed; none traversed, not; else the samples decide.
      const Eigen::Vector3d lo = ((u - reach) / kBlockSide).array().floor(), hi = ((u + reach) / kBlockSide).array().floor();
      bool all_full = true, any_traversed = false;
      for (int bx = static_cast<int>(lo.x()); bx <= static_cast<int>(hi.x()); ++bx)
        for (int by = static_cast<int>(lo.y()); by <= static_cast<int>(hi.y()); ++by)
          for (int bz = static_cast<int>(lo.z()); bz <= static_cast<int>(hi.z()); ++bz) {
            const uint8_t state = block_state_[index_of(bx, by, bz)];
            all_full = all_full && state == kFull;
            any_traversed = any_traversed || state == kFull || state == kPartial;
          }
      bool observed = all_full;
      if (!all_full && any_traversed)
        for (const Eigen::Vector3d& o : offsets)
          if (sample(u + o)) {
            observed = true;
            break;
          }
      if (observed) mask[grid.linear_index(i_, j, k)] = 1;
    });
  });
  return mask;
}

size_t WorldVisibility::bytes() const {
  return block_table_.size() * (sizeof(uint32_t) + 1) + blocks_ * kBlockWords * sizeof(uint64_t);
}

size_t WorldVisibility::cells_traversed() const {
  size_t n = 0;
  for (size_t w = 0; w < blocks_ * kBlockWords; ++w) n += static_cast<size_t>(std::popcount(words_[w]));
  return n;
}

std::vector<uint8_t> exact_lidar_mask(const std::vector<LidarRay>& rays, const GridSpec& grid,
                                      const Eigen::Isometry3d& world_from_ego) {
  const Eigen::Isometry3d ego_from_world = world_from_ego.inverse();
  tbb::enumerable_thread_specific<std::vector<uint8_t>> masks([&] { return std::vector<uint8_t>(grid.voxel_count(), 0); });
  tbb::parallel_for(tbb::blocked_range<size_t>(0, rays.size(), 4096), [&](const tbb::blocked_range<size_t>& r) {
    std::vector<uint8_t>& mask = masks.local();
    for (size_t n = r.begin(); n != r.end(); ++n)
      traverse_voxels(grid, ego_from_world * rays[n].from.cast<double>(), ego_from_world * rays[n].to.cast<double>(),
                      [&](int i, int j, int k) { mask[grid.linear_index(i, j, k)] = 1; });
  });
  std::vector<uint8_t> mask(grid.voxel_count(), 0);
  for (const auto& part : masks)
    for (size_t v = 0; v < mask.size(); ++v) mask[v] |= part[v];
  return mask;
}

double mask_iou(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b) {
  if (a.size() != b.size()) throw Error("mask IoU: the masks differ in size");
  size_t both = 0, either = 0;
  for (size_t v = 0; v < a.size(); ++v) {
    both += a[v] && b[v];
    either += a[v] || b[v];
  }
  return either == 0 ? 1.0 : static_cast<double>(both) / static_cast<double>(either);
}

}  // namespace wildocc
