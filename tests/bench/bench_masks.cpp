// Prints what generate's mask_lidar carry-over costs and how far it is from
// exact traversal of every ray in each scan's own grid (lidar_masks.h):
//   bench_masks SEQ [WINDOW [CELL_PER_VOXEL [CHECKED [SAMPLES]]]]
// WINDOW: the first WINDOW scans (default all) are the window, every scan's
// grid kept; CELL_PER_VOXEL: the world cell in voxels (default the
// pipeline's); CHECKED: how many scans, evenly spread, get the exact mask
// too (default 5); SAMPLES: points per axis a voxel samples (default the
// pipeline's). BENCH_THREADS=N caps the threads, BENCH_STRIDE=N reorders
// the scans, BENCH_MASKS_STEPS times the bare traversal. With the synthetic world's truth beside SEQ
// (SEQ/wildocc_truth), its mask_lidar is compared as well.
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <optional>

#include <atomic>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "core/formats/npz.h"
#include "core/grid/voxel_traversal.h"
#include "core/pipeline/gt_config.h"
#include "core/pipeline/lidar_masks.h"
#include "core/rellis/layout.h"
#include "core/rellis/sequence.h"

using namespace wildocc;
namespace fs = std::filesystem;

namespace {
double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

size_t count(const std::vector<uint8_t>& m) {
  size_t n = 0;
  for (uint8_t v : m) n += v != 0;
  return n;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench_masks SEQ [WINDOW [CELL_PER_VOXEL [CHECKED]]]\n");
    return 2;
  }
  std::optional<tbb::global_control> threads;
  if (const char* n = std::getenv("BENCH_THREADS"))
    threads.emplace(tbb::global_control::max_allowed_parallelism, std::stoul(n));
  const Sequence seq = Sequence::open(argv[1]);
  const size_t window = argc > 2 ? std::min<size_t>(std::stoul(argv[2]), seq.size()) : seq.size();
  const double cell_per_voxel = argc > 3 ? std::stod(argv[3]) : kMaskCellPerVoxel;
  const size_t checked = argc > 4 ? std::stoul(argv[4]) : 5;
  const int samples = argc > 5 ? std::stoi(argv[5]) : kMaskSamplesPerAxis;
  const GtConfig c;

  auto t = std::chrono::steady_clock::now();
  // The rays scan by scan, in the order the traversal takes them
  // (BENCH_STRIDE=N: scans 0, N, 2N, ..., then 1, N + 1, ...).
  std::vector<LidarRay> rays;
  const size_t stride = std::getenv("BENCH_STRIDE") ? std::stoul(std::getenv("BENCH_STRIDE")) : 1;
  for (size_t start = 0; start < stride; ++start)
    for (size_t i = start; i < window; i += stride) {
      const std::vector<LidarRay> scan = window_rays(seq, i, i + 1, c);
      rays.insert(rays.end(), scan.begin(), scan.end());
    }
  if (std::getenv("BENCH_SORT")) {
    const size_t chunk = std::stoul(std::getenv("BENCH_SORT"));
    const auto key = [](const LidarRay& r) {
      const auto q = [](float v) { return static_cast<uint64_t>(static_cast<int64_t>(std::floor(v / 0.4f)) + (1 << 20)); };
      uint64_t x = q(r.to.x()), y = q(r.to.y()), z = q(r.to.z()), m = 0;
      for (int b = 0; b < 21; ++b) m |= ((x >> b) & 1) << (3 * b) | ((y >> b) & 1) << (3 * b + 1) | ((z >> b) & 1) << (3 * b + 2);
      return m;
    };
    for (size_t s0 = 0; s0 < rays.size(); s0 += chunk)
      std::sort(rays.begin() + s0, rays.begin() + std::min(rays.size(), s0 + chunk),
                [&](const LidarRay& p, const LidarRay& q) { return key(p) < key(q); });
  }
  std::printf("rays: %zu from %zu scans, read in %.2f s\n", rays.size(), window, seconds_since(t));

  if (std::getenv("BENCH_MASKS_STEPS")) {  // one thread: the bare traversal against the visibility's
    const size_t n = std::min<size_t>(rays.size(), 1000000);
    const VoxelIndex dims{1 << 14, 1 << 14, 1 << 12};
    const Eigen::Vector3d lo = rays[0].from.cast<double>() - Eigen::Vector3d(800, 800, 200);
    size_t steps = 0, sum = 0;
    t = std::chrono::steady_clock::now();
    for (size_t r = 0; r < n; ++r)
      steps += traverse_voxels(dims, VoxelSegment{(rays[r].from.cast<double>() - lo) / 0.1, (rays[r].to.cast<double>() - lo) / 0.1},
                               [&](int i, int j, int k) { sum += static_cast<size_t>(i ^ j ^ k); });
    const double bare = seconds_since(t);
    std::printf("bare traversal, one thread: %.2f ns a step (%zu steps, %zu)\n", 1e9 * bare / steps, steps, sum & 1);
  }
  std::vector<Eigen::Isometry3d> grids;
  for (size_t i = 0; i < window; ++i) grids.push_back(world_from_ego(seq, i, c.grid));
  t = std::chrono::steady_clock::now();
  WorldVisibility visibility(c.grid, grids, cell_per_voxel * c.grid.voxel_size);
  std::printf("cells of %.3f m: %zu blocks, %.1f MB, set up in %.2f s\n", visibility.cell(), visibility.blocks(),
              visibility.bytes() / 1e6, seconds_since(t));
  t = std::chrono::steady_clock::now();
  const std::clock_t cpu = std::clock();
  std::atomic<size_t> steps{0};
  tbb::parallel_for(tbb::blocked_range<size_t>(0, rays.size(), 4096), [&](const tbb::blocked_range<size_t>& r) {
    size_t here = 0;
    for (size_t n = r.begin(); n != r.end(); ++n) here += visibility.add(rays[n]);
    steps += here;
  });
  const double traversal = seconds_since(t), traversal_cpu = double(std::clock() - cpu) / CLOCKS_PER_SEC;
  std::printf("traversal: %.2f s wall, %.2f s CPU (%.0f ns a ray), %zu steps (%.0f a ray), %zu cells traversed\n", traversal,
              traversal_cpu, 1e9 * traversal_cpu / rays.size(), steps.load(), double(steps.load()) / rays.size(),
              visibility.cells_traversed());
  visibility.finish();
  t = std::chrono::steady_clock::now();
  std::vector<std::vector<uint8_t>> carried(window);
  for (size_t i = 0; i < window; ++i) carried[i] = visibility.mask(c.grid, grids[i], samples);
  std::printf("carry-over: %.4f s a grid\n", seconds_since(t) / window);

  const fs::path truth_dir = fs::path(argv[1]) / "wildocc_truth";
  double iou_sum = 0, truth_sum = 0, exact_truth_sum = 0;
  size_t truths = 0;
  for (size_t n = 0; n < checked; ++n) {
    const size_t i = checked == 1 ? window / 2 : n * (window - 1) / (checked - 1);
    t = std::chrono::steady_clock::now();
    const std::vector<uint8_t> exact = exact_lidar_mask(rays, c.grid, grids[i]);
    const double exact_seconds = seconds_since(t);
    // Voxels holding a return of the window, and how far each missed one is from the scan's sensor.
    std::vector<uint8_t> hits(exact.size(), 0);
    const Eigen::Isometry3d ego_from_world = grids[i].inverse();
    for (const LidarRay& r : rays)
      if (const auto v = c.grid.voxel_of(ego_from_world * r.to.cast<double>())) hits[c.grid.linear_index((*v)[0], (*v)[1], (*v)[2])] = 1;
    size_t missed = 0, extra = 0, missed_hits = 0, missed_far = 0;
    const Eigen::Vector3d sensor = c.grid.sensor_to_ego.translation();
    for (size_t v = 0; v < exact.size(); ++v) {
      missed += exact[v] && !carried[i][v];
      extra += !exact[v] && carried[i][v];
      if (exact[v] && !carried[i][v]) {
        missed_hits += hits[v];
        const auto [a, b, k] = c.grid.unravel(v);
        missed_far += (c.grid.center(a, b, k) - sensor).norm() > 15;
      }
    }
    const double iou = mask_iou(exact, carried[i]);
    iou_sum += iou;
    std::printf("scan %4zu: exact %zu voxels (%.2f s), carried %zu: IoU %.4f, %zu missed (%zu holding a return, %zu beyond 15 m), %zu extra",
                i, count(exact), exact_seconds, count(carried[i]), iou, missed, missed_hits, missed_far, extra);
    const fs::path truth = truth_dir / (layout::frame_name(seq.frame(i)) + ".npz");
    if (fs::exists(truth)) {
      const auto arrays = read_npz(truth);
      if (const auto m = arrays.find("mask_lidar"); m != arrays.end()) {
        const std::vector<uint8_t> truth_mask(m->second.data.begin(), m->second.data.end());
        const double with_truth = mask_iou(truth_mask, carried[i]), exact_with_truth = mask_iou(truth_mask, exact);
        truth_sum += with_truth;
        exact_truth_sum += exact_with_truth;
        ++truths;
        std::printf("; truth %zu: IoU carried %.4f, exact %.4f", count(truth_mask), with_truth, exact_with_truth);
      }
    }
    std::printf("\n");
  }
  if (checked > 0) std::printf("mean IoU carried vs exact: %.4f\n", iou_sum / checked);
  if (truths > 0)
    std::printf("mean IoU against the truth: carried %.4f, exact %.4f\n", truth_sum / truths, exact_truth_sum / truths);
  return 0;
}
