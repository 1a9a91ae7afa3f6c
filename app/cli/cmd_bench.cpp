// `wildocc bench generate`: the pipeline's speed on the default synthetic
// sequence — per-stage time and peak memory per window, amortized scans/s,
// vote throughput. `wildocc bench accuracy`: the generated ground truth
// against the synthetic truth over worlds × window lengths × settings, mean ±
// spread. Benchmarks: they print figures and assert nothing.
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/cli/commands.h"
#include "core/common/atomic_file.h"
#include "core/common/progress.h"
#include "core/metrics/evaluate.h"
#include "core/metrics/seed_spread.h"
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
  std::optional<std::filesystem::path> plot;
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
  if (o.depth_ground) config.use_depth_ground(*o.depth_ground);
  if (o.depth_non_ground) config.use_depth_non_ground(*o.depth_non_ground);
  const Sequence seq = Sequence::open(sequence);
  const std::filesystem::path out = o.work / ("gt-" + config.hash(seq.ontology()));
  std::filesystem::remove_all(out);  // a benchmark measures a cold run, not a resumed one
  const GenerateReport r = generate_ground_truth(seq, out, config, progress);
  std::printf("\nwildocc generate on %zu synthetic scans (%s, window %d)\n", seq.size(), mode_name(config.mode).c_str(),
              config.window);
  for (const auto& w : r.windows) {
    std::printf("window %zu-%zu: %zu points kept of %zu, %zu faces, peak RSS %.2f GB\n", w.first, w.last - 1, w.points,
                w.raw_points, w.faces, w.peak_rss_gb);
    for (const auto& [mesh, depth] : w.depths)
      std::printf("  %-22s depth %d, finest cell %.3f m\n", mesh.c_str(), depth.first, depth.second);
    double total = 0;
    for (const auto& [stage, seconds] : w.seconds) {
      std::printf("  %-22s %8.2f s\n", stage.c_str(), seconds);
      total += seconds;
    }
    std::printf("  %-22s %8.2f s\n", "window total", total);
  }
  std::printf("amortized: %.2f scans/s (%.1f s for %zu scans)\n", r.scans_written / r.seconds, r.seconds, r.scans_written);
  std::printf("vote: %.2f M voxels/s (%zu voxels)\n", r.voxels_voted / r.vote_seconds / 1e6, r.voxels_voted);
  if (o.plot) {  // the stages' seconds summed over the windows, as bars
    nlohmann::json stages = nlohmann::json::object();
    for (const auto& w : r.windows)
      for (const auto& [stage, seconds] : w.seconds) stages[stage] = stages.value(stage, 0.0) + seconds;
    char title[160];
    std::snprintf(title, sizeof title, "wildocc generate, %zu synthetic scans: %.2f scans/s", seq.size(), r.scans_written / r.seconds);
    write_plot("stages", nlohmann::json{{"title", title}, {"stages", stages}}.dump(), *o.plot);
    std::printf("plot: %s\n", o.plot->c_str());
  }
}

struct AccuracyOptions {
  std::filesystem::path work = "wildocc-accuracy";
  int worlds = 3;
  uint64_t first_seed = 101;
  std::vector<int> windows{80, 200, 400};
  std::vector<std::string> settings{"paper", "single", "size"};
  double cell_ground = 0.15, cell_non_ground = 0.08, tile = 0;
  std::vector<std::filesystem::path> configs;  // more rows: generate config files
  std::optional<std::filesystem::path> table;
  double void_share = synth::LidarConfig{}.void_share;  // the worlds' unlabelled returns
  std::vector<std::string> unlabelled;  // each row once per unlabelled_points value; empty: the row's own
};

struct AccuracySetting {
  std::string name;
  GtConfig config;
};

// Each row once per way of treating unlabelled returns (GtConfig::unlabelled_points).
std::vector<AccuracySetting> each_unlabelled_mode(const std::vector<AccuracySetting>& rows, const std::vector<std::string>& modes) {
  if (modes.empty()) return rows;
  std::vector<AccuracySetting> out;
  for (const AccuracySetting& row : rows)
    for (const std::string& mode : modes) {
      AccuracySetting r = row;
      r.config.unlabelled_points = mode;
      r.name += ", unlabelled: " + mode;
      out.push_back(r);
    }
  return out;
}

std::vector<AccuracySetting> accuracy_settings(const AccuracyOptions& o) {
  // The paper's pipeline as published, which is also the pipeline the docs'
  // bench tables of 2026-12-17/18 measured (f6bece1, 5ffed01, d38452a): each
  // default added since is switched off here, so these rows keep scoring what
  // those tables say. Its JSON is the whole default config of f6bece1.
  GtConfig published = GtConfig::paper_depths();
  published.occupy_points = "none";       // no point occupies a voxel by itself (default all since ba0807c)
  published.surface_thin_non_ground = 0;  // every aggregated point into Poisson (0.12 m since f12909f)
  published.min_piece_faces = 0;          // every mesh piece kept (50 since f9f431b)
  AccuracySetting paper{"c2f, depth 8 / 10 (paper preset)", published};
  AccuracySetting single{"single, depth 10", published};
  single.config.mode = ReconstructionMode::Single;
  AccuracySetting by_size{"", published};
  by_size.config.cell_ground = o.cell_ground;
  by_size.config.cell_non_ground = o.cell_non_ground;
  by_size.config.tile = o.tile;
  char name[96];
  std::snprintf(name, sizeof name, o.tile > 0 ? "c2f, cell %.3g / %.3g m, tiles %.3g m" : "c2f, cell %.3g / %.3g m", o.cell_ground,
                o.cell_non_ground, o.tile);
  by_size.name = name;
  std::vector<AccuracySetting> chosen;
  for (const std::string& name : o.settings) {
    const std::string base = name.substr(0, name.find('+'));
    if (name == "default") {  // what `wildocc generate` runs with no flags
      chosen.push_back({"default (c2f, cell 0.15 / 0.08 m, trees their own mesh at 0.12 m, + points)", GtConfig{}});
      continue;
    }
    AccuracySetting row = base == "paper" ? paper : base == "single" ? single : by_size;
    if (name.ends_with("+points")) {  // the window's points occupy their voxels too
      row.config.occupy_points = "all";
      row.name += ", + points";
    }
    chosen.push_back(row);
  }
  for (const auto& file : o.configs) chosen.push_back({"config " + file.filename().string(), GtConfig::from_yaml_file(file)});
  return each_unlabelled_mode(chosen, o.unlabelled);
}

// One world of `scans` scans (its observed mask over the same window), kept
// for reruns. Worlds without unlabelled returns keep the folder name they had
// before there were any, so the tables measured on them rerun on them.
std::filesystem::path accuracy_world(const AccuracyOptions& o, uint64_t seed, int scans, Progress& progress) {
  char void_part[32] = "";
  if (o.void_share > 0) std::snprintf(void_part, sizeof void_part, "-void%g", o.void_share);
  const std::filesystem::path root = o.work / ("world-s" + std::to_string(seed) + "-n" + std::to_string(scans) + void_part);
  const std::filesystem::path sequence = root / "00000";
  if (!std::filesystem::exists(sequence / "synth.yaml")) {
    synth::SynthConfig config = synth::SynthConfig::preset("small");
    config.seed = seed;
    config.scans = scans;
    config.window = scans;
    config.image_every = 0;  // the pipeline reads no image
    config.lidar.void_share = o.void_share;
    synth::synthesize(root, config, Ontology::default_ontology(), progress);
  }
  return sequence;
}

struct AccuracyCell {
  std::vector<double> iou, miou, iou_observed, miou_observed, seconds;
  // 255 written where the truth is occupied (share of those voxels, observed), and the
  // observed geometry IoU with 255 counted occupied: what the unlabelled_points rows differ in.
  std::vector<double> ignore_share_observed, iou_ignore_occupied_observed;
};

// The unlabelled_points rows' own table: how much of the occupied truth each leaves 255.
std::string unlabelled_table(const std::vector<int>& windows, const std::vector<AccuracySetting>& settings,
                             const std::vector<std::vector<AccuracyCell>>& cells) {
  std::ostringstream table;
  table << "| window | setting | occupied voxels written 255, observed | IoU, observed, 255 counted occupied |\n|---|---|---|---|\n";
  for (size_t n = 0; n < windows.size(); ++n)
    for (size_t s = 0; s < settings.size(); ++s) {
      const AccuracyCell& c = cells[n][s];
      table << "| " << windows[n] << " scans | " << settings[s].name << " | " << format_spread(seed_spread(c.ignore_share_observed), 100)
            << " | " << format_spread(seed_spread(c.iou_ignore_occupied_observed), 100) << " |\n";
    }
  return table.str();
}

void run_accuracy(const AccuracyOptions& o) {
  const Ontology& ontology = Ontology::default_ontology();
  TerminalProgress progress(true);
  const std::vector<AccuracySetting> settings = accuracy_settings(o);
  // cells[window][setting]
  std::vector<std::vector<AccuracyCell>> cells(o.windows.size(), std::vector<AccuracyCell>(settings.size()));
  for (int w = 0; w < o.worlds; ++w)
    for (size_t n = 0; n < o.windows.size(); ++n) {
      const uint64_t seed = o.first_seed + static_cast<uint64_t>(w);
      const std::filesystem::path sequence = accuracy_world(o, seed, o.windows[n], progress);
      const Sequence seq = Sequence::open(sequence);
      for (size_t s = 0; s < settings.size(); ++s) {
        GtConfig config = settings[s].config;
        config.window = o.windows[n];
        const std::filesystem::path out = sequence.parent_path() / ("gt-" + config.hash(seq.ontology()));
        std::filesystem::remove_all(out);  // cold runs: the time is part of the table
        const GenerateReport r = generate_ground_truth(seq, out, config, progress);
        EvalOptions eval;
        eval.grid = config.grid;
        const EvalResult all = evaluate_folders(sequence / synth::kTruthDir, out, eval, ontology, progress);
        eval.mask = kObservedMask;
        const EvalResult observed = evaluate_folders(sequence / synth::kTruthDir, out, eval, ontology, progress);
        AccuracyCell& cell = cells[n][s];
        cell.iou.push_back(all.matrix.geometry_iou());
        cell.miou.push_back(all.matrix.miou(ontology.evaluated_ids()));
        cell.iou_observed.push_back(observed.matrix.geometry_iou());
        cell.miou_observed.push_back(observed.matrix.miou(ontology.evaluated_ids()));
        cell.seconds.push_back(r.seconds);
        cell.ignore_share_observed.push_back(observed.matrix.ignore_share_of_occupied());
        cell.iou_ignore_occupied_observed.push_back(observed.matrix.geometry_iou_ignore_occupied());
        std::printf("world seed %llu, %d scans, %s: IoU %.2f / mIoU %.2f, observed %.2f / %.2f, %.1f s\n",
                    static_cast<unsigned long long>(seed), o.windows[n], settings[s].name.c_str(), 100 * cell.iou.back(),
                    100 * cell.miou.back(), 100 * cell.iou_observed.back(), 100 * cell.miou_observed.back(), r.seconds);
        std::fflush(stdout);  // beside the progress bar on stderr
      }
    }
  std::ostringstream table;
  table << "| window | setting | IoU, all voxels | mIoU, all | IoU, LiDAR-observed | mIoU, observed | seconds |\n"
        << "|---|---|---|---|---|---|---|\n";
  for (size_t n = 0; n < o.windows.size(); ++n)
    for (size_t s = 0; s < settings.size(); ++s) {
      const AccuracyCell& c = cells[n][s];
      table << "| " << o.windows[n] << " scans | " << settings[s].name << " | " << format_spread(seed_spread(c.iou), 100)
            << " | " << format_spread(seed_spread(c.miou), 100) << " | " << format_spread(seed_spread(c.iou_observed), 100)
            << " | " << format_spread(seed_spread(c.miou_observed), 100) << " | " << format_spread(seed_spread(c.seconds))
            << " |\n";
    }
  std::printf("\nground truth against the synthetic truth, %d worlds (seeds %llu..%llu), mean ± sample std, %%:\n%s",
              o.worlds, static_cast<unsigned long long>(o.first_seed),
              static_cast<unsigned long long>(o.first_seed + static_cast<uint64_t>(o.worlds) - 1), table.str().c_str());
  std::string tables = table.str();
  if (!o.unlabelled.empty()) {
    const std::string extra = unlabelled_table(o.windows, settings, cells);
    std::printf("\nunlabelled returns (worlds with --void-share %g):\n%s", o.void_share, extra.c_str());
    tables += "\n" + extra;
  }
  if (o.table) write_file_atomically(*o.table, tables);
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
  generate->add_option("--depth-ground", o->depth_ground, "Poisson depth of the ground mesh (instead of the default cell size)");
  generate->add_option("--depth-non-ground", o->depth_non_ground, "Poisson depth of the non-ground meshes (instead of the default cell size)");
  generate->add_option("--plot", o->plot, "also draw the stage times as bars into a PNG");
  generate->callback([o] { run_generate(*o); });
  auto a = std::make_shared<AccuracyOptions>();
  auto* accuracy = bench->add_subcommand(
      "accuracy", "Score the generated ground truth against the synthetic truth: worlds × window lengths × settings, mean ± spread");
  accuracy->add_option("--work", a->work, "working folder (the worlds are kept for reruns)")->capture_default_str();
  accuracy->add_option("--worlds", a->worlds, "synthetic worlds (seeds --first-seed, +1, ...)")->check(CLI::Range(1, 20))->capture_default_str();
  accuracy->add_option("--first-seed", a->first_seed, "seed of the first world")->capture_default_str();
  accuracy->add_option("--windows", a->windows, "window lengths in scans (one world of each length per seed)")
      ->check(CLI::PositiveNumber)->delimiter(',')->capture_default_str();
  accuracy->add_option("--settings", a->settings,
                       "rows: paper (the published pipeline: c2f, depths 8 / 10, every point into Poisson, every mesh piece kept, no point occupancy), single (the same, one mesh at depth 10), size (the same, c2f by cell size), default (generate with no flags); NAME+points: the same with "
                       "the window's points occupying their voxels")
      ->check(CLI::IsMember({"paper", "single", "size", "paper+points", "single+points", "size+points", "default"}))
      ->delimiter(',')
      ->capture_default_str();
  accuracy->add_option("--cell-ground", a->cell_ground, "the by-size setting's finest ground cell, metres")->check(CLI::Range(0.001, 10.0))->capture_default_str();
  accuracy->add_option("--cell-non-ground", a->cell_non_ground, "its finest non-ground cell, metres")->check(CLI::Range(0.001, 10.0))->capture_default_str();
  accuracy->add_option("--tile", a->tile, "the by-size setting in XY tiles of this side, metres (0: one mesh each)")->check(CLI::Range(0.0, 100000.0))->capture_default_str();
  accuracy->add_option("--config", a->configs, "more rows: generate config files (e.g. resources/configs/generate-paper-depths.yaml), each a row named by its file")
      ->check(CLI::ExistingFile);
  accuracy->add_option("--table", a->table, "also write the table (markdown) to this file");
  accuracy->add_option("--void-share", a->void_share, "the worlds' share of returns left unlabelled (synth --void-share; 0: none)")
      ->check(CLI::Range(0.0, 1.0))->capture_default_str();
  accuracy->add_option("--unlabelled", a->unlabelled,
                       "each row once per way of treating unlabelled returns (generate --unlabelled-points), e.g. geometry,drop,vote; "
                       "adds a table of the voxels written 255")
      ->check(CLI::IsMember({"geometry", "drop", "vote"}))->delimiter(',');
  accuracy->callback([a] { run_accuracy(*a); });
}

}  // namespace wildocc::cli
