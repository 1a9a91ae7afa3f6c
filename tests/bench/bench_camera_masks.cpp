// Prints how far generate's mask_camera is from the synthetic truth's, and why:
//   bench_camera_masks SEQ GENERATED [STEP]
// SEQ: a synthetic sequence (its truth in SEQ/wildocc_truth); GENERATED:
// `wildocc generate`'s folder for it. For each scan generate wrote, three
// masks: the truth's (every pixel walked through the truth's occupancy, as
// synth writes it, recomputed here so that worlds synthesized before the
// definition serve too), generate's as written (its pixel step through its
// labels), and every pixel through generate's labels. Their IoUs split the gap
// into the pixel step's part and the labels' part (occluders generate put
// elsewhere). STEP: another pixel step to time and compare (default 1).
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>

#include "core/formats/npz.h"
#include "core/formats/occupancy_io.h"
#include "core/grid/ray_visibility.h"
#include "core/ontology/ontology.h"
#include "core/pipeline/camera_masks.h"
#include "core/pipeline/gt_config.h"
#include "core/rellis/layout.h"
#include "core/rellis/sequence.h"

using namespace wildocc;
namespace fs = std::filesystem;

namespace {
std::vector<uint8_t> occupied_of(const OccupancyGrid& grid) {
  std::vector<uint8_t> occupied(grid.size());
  for (size_t v = 0; v < grid.size(); ++v) occupied[v] = grid.labels()[v] != kEmpty;
  return occupied;
}

struct Pooled {
  size_t both = 0, either = 0, scans = 0;
  double lowest = 1;
  void add(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b) {
    size_t n_both = 0, n_either = 0;
    for (size_t v = 0; v < a.size(); ++v) n_both += a[v] && b[v], n_either += a[v] || b[v];
    both += n_both, either += n_either, ++scans;
    lowest = std::min(lowest, n_either ? double(n_both) / n_either : 1.0);
  }
  void print(const char* what) const {
    std::printf("%-44s pooled IoU %.4f, lowest scan %.4f (%zu scans)\n", what, either ? double(both) / either : 1.0,
                lowest, scans);
  }
};

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: bench_camera_masks SEQ GENERATED [STEP]\n");
    return 2;
  }
  const Sequence seq = Sequence::open(argv[1]);
  const fs::path generated = argv[2];
  const int other_step = argc > 3 ? std::stoi(argv[3]) : 1;
  const GtConfig c;
  const Calibration& calibration = seq.calibration();
  const int step = CameraMasker::pixel_step_for(c.grid, calibration);
  const CameraMasker every(c.grid, calibration, 1), sampled(c.grid, calibration, step), other(c.grid, calibration, other_step);
  std::printf("image %d x %d, generate's pixel step %d (%zu rays), every pixel %zu rays, step %d %zu rays\n",
              calibration.camera.width, calibration.camera.height, step, sampled.rays(), every.rays(), other_step,
              other.rays());
  Pooled written_vs_truth, every_vs_truth, written_vs_every, other_vs_every;
  double sampled_seconds = 0, every_seconds = 0;
  for (size_t i = 0; i < seq.size(); ++i) {
    const std::string name = layout::frame_name(seq.frame(i));
    const fs::path labels = generated / (name + ".npy");
    if (!fs::exists(labels)) continue;
    const OccupancyGrid truth = read_occupancy(fs::path(argv[1]) / "wildocc_truth" / (name + ".npz"), OccupancyFormat::Occ3D,
                                               c.grid, seq.ontology());
    const OccupancyGrid mine = read_occupancy(labels, OccupancyFormat::WildOcc, c.grid, seq.ontology());
    const std::vector<uint8_t>* written = mine.mask(kMaskCamera);
    if (!written) {
      std::fprintf(stderr, "%s: no mask_camera beside it\n", labels.c_str());
      return 1;
    }
    const std::vector<uint8_t> truth_mask = every.mask(occupied_of(truth)), occupied = occupied_of(mine);
    auto t = std::chrono::steady_clock::now();
    const std::vector<uint8_t> every_mask = every.mask(occupied);
    every_seconds += seconds_since(t);
    t = std::chrono::steady_clock::now();
    const std::vector<uint8_t> other_mask = other.mask(occupied);
    sampled_seconds += seconds_since(t);
    written_vs_truth.add(*written, truth_mask);
    every_vs_truth.add(every_mask, truth_mask);
    written_vs_every.add(*written, every_mask);
    other_vs_every.add(other_mask, every_mask);
  }
  written_vs_truth.print("generate's mask_camera against the truth's:");
  every_vs_truth.print("every pixel through generate's labels, same:");
  written_vs_every.print("generate's against every pixel, its labels:");
  other_vs_every.print(("step " + std::to_string(other_step) + " against every pixel, its labels:").c_str());
  const double scans = std::max<size_t>(1, written_vs_truth.scans);
  std::printf("a scan's mask: every pixel %.1f ms, step %d %.1f ms (all threads)\n", 1e3 * every_seconds / scans,
              other_step, 1e3 * sampled_seconds / scans);
  return 0;
}
