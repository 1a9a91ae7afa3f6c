// `wildocc bench generate`: the pipeline's speed on the default synthetic
// sequence — per-stage time and peak memory per window, amortized scans/s,
// vote throughput. A benchmark: it prints figures and asserts nothing.
#include <cstdio>

#include "app/cli/commands.h"
#include "core/common/progress.h"
#include "core/ontology/ontology.h"
#include "core/pipeline/generate.h"
#include "core/rellis/sequence.h"
#include "core/synth/synth_sequence.h"

namespace wildocc::cli {

namespace {
struct BenchOptions {
  std::filesystem::path work = "wildocc-bench";
  int scans = 200;
  std::optional<std::string> mode;
  std::optional<int> depth_ground, depth_non_ground;
};

void run_generate(const BenchOptions& o) {
  const std::filesystem::path sequence = o.work / "world" / "00000";
  TerminalProgress progress(true);
  if (!std::filesystem::exists(sequence / "synth.yaml")) {
    synth::SynthConfig config = synth::SynthConfig::preset("small");
    config.scans = o.scans;
    synth::synthesize(o.work / "world", config, Ontology::default_ontology(), progress);
  }
  GtConfig config;
  if (o.mode) config.mode = parse_mode(*o.mode);
  if (o.depth_ground) config.depth_ground = *o.depth_ground;
  if (o.depth_non_ground) config.depth_non_ground = *o.depth_non_ground;
  const std::filesystem::path out = o.work / ("gt-" + config.hash());
  std::filesystem::remove_all(out);  // a benchmark measures a cold run, not a resumed one
  const Sequence seq = Sequence::open(sequence);
  const GenerateReport r = generate_ground_truth(seq, out, config, progress);
  std::printf("\nwildocc generate on %zu synthetic scans (%s, ground depth %d, non-ground depth %d, window %d)\n", seq.size(),
              mode_name(config.mode).c_str(), config.depth_ground, config.depth_non_ground, config.window);
  for (const auto& w : r.windows) {
    std::printf("window %zu-%zu: %zu points kept of %zu, %zu faces, peak RSS %.2f GB\n", w.first, w.last - 1, w.points,
                w.raw_points, w.faces, w.peak_rss_gb);
    double total = 0;
    for (const auto& [stage, seconds] : w.seconds) {
      std::printf("  %-22s %8.2f s\n", stage.c_str(), seconds);
      total += seconds;
    }
    std::printf("  %-22s %8.2f s\n", "window total", total);
  }
  std::printf("amortized: %.2f scans/s (%.1f s for %zu scans)\n", r.scans_written / r.seconds, r.seconds, r.scans_written);
  std::printf("vote: %.2f M voxels/s (%zu voxels)\n", r.voxels_voted / r.vote_seconds / 1e6, r.voxels_voted);
}
}  // namespace

void add_bench(CLI::App& app) {
  auto* bench = app.add_subcommand("bench", "Benchmarks that print figures");
  bench->require_subcommand(1);
  auto o = std::make_shared<BenchOptions>();
  auto* generate = bench->add_subcommand("generate", "Time the ground-truth pipeline on the default synthetic sequence");
  generate->add_option("--work", o->work, "working folder (the synthetic sequence is kept for reruns)")->capture_default_str();
  generate->add_option("--scans", o->scans, "scans of the synthetic sequence")->capture_default_str();
  generate->add_option("--mode", o->mode, "c2f or single")->check(CLI::IsMember({"c2f", "single"}));
  generate->add_option("--depth-ground", o->depth_ground, "Poisson depth of the ground mesh");
  generate->add_option("--depth-non-ground", o->depth_non_ground, "Poisson depth of the non-ground mesh");
  generate->callback([o] { run_generate(*o); });
}

}  // namespace wildocc::cli
