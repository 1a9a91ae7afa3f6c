#include <cstdio>

#include "app/cli/commands.h"
#include "core/common/error.h"
#include "core/common/progress.h"
#include "core/grid/grid_spec.h"
#include "core/ontology/ontology.h"
#include "core/synth/synth_sequence.h"

namespace wildocc::cli {

namespace {
struct SynthOptions {
  std::filesystem::path out = "wildocc-demo";
  std::string size = "small";
  std::optional<int> scans;
  uint64_t seed = 1;
  std::string sequence = "00000";
  int columns = 2048;
  double close_pairs = 0;
  std::string image_size = "480x300";
  int image_every = 1;
  bool no_truth = false;
  bool quiet = false;
  int window = 400;
  std::optional<std::string> grid;
  std::string layout = "sequence";
  int sequences = 5;
  std::optional<std::filesystem::path> ontology;
  synth::LidarConfig lidar;
};

void run(const SynthOptions& o) {
  synth::SynthConfig config = synth::SynthConfig::preset(o.size);
  if (o.scans) config.scans = *o.scans;
  config.seed = o.seed;
  config.sequence_name = o.sequence;
  config.lidar = o.lidar;
  config.lidar.columns = o.columns;
  if (std::sscanf(o.image_size.c_str(), "%dx%d", &config.image_width, &config.image_height) != 2 ||
      config.image_width <= 0 || config.image_height <= 0)
    throw Error("--image-size must look like 480x300");
  config.image_every = o.image_every;
  config.window = o.window;
  config.scene.close_pairs_per_100m = o.close_pairs;
  config.write_truth = !o.no_truth;
  config.grid = grid_from(o.grid);
  TerminalProgress progress(!o.quiet);
  if (o.layout == "release") {
    const auto reports = synth::synthesize_release(o.out, config, o.sequences, ontology_from(o.ontology), progress);
    double seconds = 0;
    for (const auto& r : reports) {
      std::printf("wrote %s: %d scans, %zu returns, %zu images (extrinsics in %s)\n", r.sequence.c_str(), r.scans,
                  r.returns, r.images, (o.out / synth::kReleaseCalibrationRoot / r.sequence.filename()).c_str());
      seconds += r.seconds;
    }
    std::printf("dataset root %s, split lists %s/pt_{train,val,test}.lst; took %.1f s\n",
                (o.out / synth::kReleaseRoot).c_str(), (o.out / synth::kReleaseRoot).c_str(), seconds);
    return;
  }
  const auto report = synth::synthesize(o.out, config, ontology_from(o.ontology), progress);
  std::printf("wrote %s: %d scans, %zu returns (%.0f per scan), %zu images, %zu objects, %.0f m of trail\n",
              report.sequence.c_str(), report.scans, report.returns, static_cast<double>(report.returns) / report.scans,
              report.images, report.objects, report.trail_length);
  std::printf("took %.1f s: %.2f scans/s\n", report.seconds, report.scans / report.seconds);
}
}  // namespace

void add_synth(CLI::App& app) {
  auto o = std::make_shared<SynthOptions>();
  auto* cmd = app.add_subcommand("synth", "Write a synthetic off-road sequence in the RELLIS-3D layout, with exact truth");
  cmd->add_option("--out", o->out, "dataset root to write (the sequence goes in OUT/SEQUENCE)")->capture_default_str();
  cmd->add_option("--size", o->size, "plot (20 scans), small (200), trail (2000, ~400 m)")
      ->check(CLI::IsMember({"plot", "small", "trail"}))->capture_default_str();
  cmd->add_option("--scans", o->scans, "number of scans (overrides --size)")->check(CLI::PositiveNumber);
  cmd->add_option("--close-pairs", o->close_pairs, "bushes 0.2-0.6 m from a barrier or a thin trunk, pairs per 100 m of trail (the paper's Fig. 2 case)")
      ->check(CLI::Range(0.0, 100.0))
      ->capture_default_str();
  cmd->add_option("--seed", o->seed, "random seed; the same seed writes the same files")->capture_default_str();
  cmd->add_option("--sequence", o->sequence, "sequence folder name")->capture_default_str();
  cmd->add_option("--columns", o->columns, "LiDAR columns per revolution")->check(CLI::IsMember({512, 1024, 2048}))->capture_default_str();
  cmd->add_option("--image-size", o->image_size, "camera image WIDTHxHEIGHT (1920x1200 is RELLIS's full size)")->capture_default_str();
  cmd->add_option("--image-every", o->image_every, "one image every N scans, 0 for none")->check(CLI::NonNegativeNumber)->capture_default_str();
  cmd->add_option("--range-noise", o->lidar.range_noise, "LiDAR range noise, metres (1 sigma)")->capture_default_str();
  cmd->add_option("--dropout", o->lidar.dropout, "fraction of returns dropped at random")->check(CLI::Range(0.0, 1.0))->capture_default_str();
  cmd->add_option("--boundary-noise", o->lidar.boundary_noise, "chance a point near a class boundary takes the neighbour's label")
      ->check(CLI::Range(0.0, 1.0))->capture_default_str();
  cmd->add_option("--boundary-width", o->lidar.boundary_width, "how near a boundary counts, metres")->capture_default_str();
  cmd->add_option("--random-noise", o->lidar.random_noise, "chance a point takes a random class")->check(CLI::Range(0.0, 1.0))->capture_default_str();
  cmd->add_option("--void-share", o->lidar.void_share,
                  "share of returns left unlabelled (raw 0, void) as in the real scans (~19 %): far, foliage edges, grazing "
                  "surfaces; 0 for none")
      ->check(CLI::Range(0.0, 1.0))->capture_default_str();
  cmd->add_option("--window", o->window, "scans per observed-mask window")->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_flag("--no-truth", o->no_truth, "skip the truth grids");
  cmd->add_option("--layout", o->layout,
                  "sequence: OUT/SEQUENCE as our writer lays it out; release: OUT/Rellis-3D/0000N and OUT/Rellis_3D/0000N "
                  "exactly as the release's zips unpack")
      ->check(CLI::IsMember({"sequence", "release"}))->capture_default_str();
  cmd->add_option("--sequences", o->sequences, "sequences of a release layout (seeds SEED, SEED+1, ...)")
      ->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_option("--grid", o->grid, kGridHelp);
  cmd->add_option("--ontology", o->ontology, "ontology YAML (default: built-in RELLIS-3D)")->check(CLI::ExistingFile);
  cmd->add_flag("-q,--quiet", o->quiet, "no progress bar");
  cmd->callback([o] { run(*o); });
}

}  // namespace wildocc::cli
