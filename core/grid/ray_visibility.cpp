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
#include "core/grid/lattice_walk.h"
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

// Whether any cell of the box [lo, hi] (cells, inclusive) that lies in block
// `block` is set in its words (word z, bit x | y << 3: word_of, bit_of).
bool box_traversed_in_block(const uint64_t* words, const std::array<int, 3>& block,
                            const std::array<int, 3>& lo, const std::array<int, 3>& hi) {
  int from[3], to[3];
  for (int a = 0; a < 3; ++a) {
    from[a] = std::max(lo[a] - block[a] * kBlockSide, 0);
    to[a] = std::min(hi[a] - block[a] * kBlockSide, kBlockSide - 1);
  }
  const uint64_t row = ((uint64_t{1} << (to[0] - from[0] + 1)) - 1) << from[0];
  uint64_t plane = 0;
  for (int y = from[1]; y <= to[1]; ++y) plane |= row << (kBlockSide * y);
  for (int z = from[2]; z <= to[2]; ++z)
    if (words[z] & plane) return true;
  return false;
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

size_t WorldVisibility::add(const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  if (blocks_ == 0) return 0;
  // Two levels (lattice_walk.h): the blocks the segment crosses, then its
  // cells in each block kept that is not yet full. Near the sensors most
  // blocks soon are: every cell in them traversed, nothing left for a ray to
  // add (a union: the cells marked do not depend on which rays came first).
  // The cells are those traverse_voxels gives at the cells' resolution
  // (test_masks compares them). 0.85 against 0.95 µs a ray with
  // traverse_voxels at both levels, which clipped again in every block
  // (world 101, 400 scans, one thread); bricks of 4³ cells as a third level
  // halved the cell steps but cost more in their setup (0.86 µs), and
  // fetching the open blocks' words ahead of the walk lost too (1.12 µs).
  const Eigen::Vector3d a = (from - origin_) / cell_, b = (to - origin_) / cell_;
  const LatticeSegment s(a, b);
  const std::array<int, 3> cells{cells_[0], cells_[1], cells_[2]};
  double t0 = 0, t1 = 1;
  const bool end_inside = (b.array() >= 0).all() && (b.array() < Eigen::Array3d(cells[0], cells[1], cells[2])).all();
  const bool crosses = s.clip(cells, t0, t1);
  if (!crosses && !end_inside) return 0;

  const auto block_index = [&](int bx, int by, int bz) {
    return (static_cast<size_t>(bx) * static_cast<size_t>(block_dims_[1]) + static_cast<size_t>(by)) *
               static_cast<size_t>(block_dims_[2]) + static_cast<size_t>(bz);
  };
  // Sets a cell's bit (i, j, k: within its block); read before writing, most
  // cells are crossed by many rays.
  const auto mark = [](uint64_t* words, int i, int j, int k) {
    std::atomic_ref<uint64_t> word(words[word_of(i, j, k)]);
    const uint64_t bit = bit_of(i, j, k);
    if (!(word.load(std::memory_order_relaxed) & bit)) word.fetch_or(bit, std::memory_order_relaxed);
  };
  // A block every cell of which was traversed becomes full.
  const auto settle = [&](size_t index, uint64_t* words) {
    uint64_t all = ~uint64_t{0};
    for (size_t w = 0; w < kBlockWords; ++w) all &= std::atomic_ref<uint64_t>(words[w]).load(std::memory_order_relaxed);
    if (all == ~uint64_t{0}) std::atomic_ref<uint8_t>(block_state_[index]).store(kFull, std::memory_order_relaxed);
  };
  // The state table is small enough to stay in cache; the blocks' own words are not.
  const auto open_words = [&](size_t index) -> uint64_t* {
    if (std::atomic_ref<uint8_t>(block_state_[index]).load(std::memory_order_relaxed) != kOpen) return nullptr;
    return &words_[(block_table_[index] - 1) * kBlockWords];
  };
  size_t stepped = 0;
  constexpr std::array<int, 3> kOneBlock{kBlockSide, kBlockSide, kBlockSide};
  if (crosses)
    walk_lattice<kBlockSide>(s, {0, 0, 0}, {block_dims_[0], block_dims_[1], block_dims_[2]}, t0, t1,
                             [&](const std::array<int, 3>& block, double t_in, double t_out) {
                               const size_t index = block_index(block[0], block[1], block[2]);
                               uint64_t* words = open_words(index);
                               if (!words) return true;
                               const std::array<int, 3> corner{block[0] * kBlockSide, block[1] * kBlockSide,
                                                               block[2] * kBlockSide};
                               walk_lattice<1>(s, corner, kOneBlock, t_in, t_out, [&](const std::array<int, 3>& c, double, double) {
                                 mark(words, c[0] & kBlockMask, c[1] & kBlockMask, c[2] & kBlockMask);
                                 ++stepped;
                                 return true;
                               });
                               settle(index, words);
                               return true;
                             });
  // The end point's cell (half-open: the one its point lies in), which the
  // walk leaves out when the end lies on a boundary.
  if (end_inside) {
    const int i = static_cast<int>(std::floor(b.x())), j = static_cast<int>(std::floor(b.y())), k = static_cast<int>(std::floor(b.z()));
    const size_t index = block_index(i >> kBlockBits, j >> kBlockBits, k >> kBlockBits);
    if (uint64_t* words = open_words(index)) {
      mark(words, i & kBlockMask, j & kBlockMask, k & kBlockMask);
      settle(index, words);
    }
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
  // Samples nearest the centre first: an observed voxel is most often
  // decided by them (the answer is the same in any order: any sample).
  std::stable_sort(offsets.begin(), offsets.end(),
                   [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return a.squaredNorm() < b.squaredNorm(); });
  const auto sample = [&](const Eigen::Vector3d& u) {
    // Truncation is the floor here: every sample lies in a kept block's
    // neighbourhood, a block of room inside the cells' origin (u >= 0).
    const int i = static_cast<int>(u.x()), j = static_cast<int>(u.y()), k = static_cast<int>(u.z());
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
      // The cells of the voxel's box (one or two blocks along each axis; every
      // voxel centre lies in a kept block, and a block of room surrounds them):
      // all in full blocks, observed; none traversed, not (no sample can fall
      // outside them); else the samples decide. Testing the box's cells against
      // the blocks' words spares most unobserved voxels their 64 samples: 84 % of
      // the samples were theirs (world 101, 80 scans).
      const Eigen::Vector3d cell_lo = (u - reach).array().floor(), cell_hi = (u + reach).array().floor();
      const std::array<int, 3> c_lo{static_cast<int>(cell_lo.x()), static_cast<int>(cell_lo.y()),
                                    static_cast<int>(cell_lo.z())};
      const std::array<int, 3> c_hi{static_cast<int>(cell_hi.x()), static_cast<int>(cell_hi.y()),
                                    static_cast<int>(cell_hi.z())};
      bool all_full = true, any_traversed = false;
      for (int bx = c_lo[0] >> kBlockBits; bx <= c_hi[0] >> kBlockBits; ++bx)
        for (int by = c_lo[1] >> kBlockBits; by <= c_hi[1] >> kBlockBits; ++by)
          for (int bz = c_lo[2] >> kBlockBits; bz <= c_hi[2] >> kBlockBits; ++bz) {
            const size_t index = index_of(bx, by, bz);
            const uint8_t state = block_state_[index];
            if (state == kFull) {
              any_traversed = true;
              continue;
            }
            all_full = false;
            if (state != kPartial || any_traversed) continue;
            any_traversed = box_traversed_in_block(&words_[(block_table_[index] - 1) * kBlockWords],
                                                   {bx, by, bz}, c_lo, c_hi);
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
