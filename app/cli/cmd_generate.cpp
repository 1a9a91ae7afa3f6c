#include <algorithm>
#include <cstdio>
#include <functional>

#include "app/cli/commands.h"
#include "core/common/error.h"
#include "core/common/progress.h"
#include "core/grid/grid_spec.h"
#include "core/ontology/ontology.h"
#include "core/pipeline/generate.h"
#include "core/pipeline/generate_dataset.h"
#include "core/pipeline/generate_shard.h"
#include "core/pipeline/reconstruct.h"
#include "core/rellis/dataset.h"
#include "core/rellis/sequence.h"

namespace wildocc::cli {

namespace {
struct GenerateOptions {
  std::string input;
  std::filesystem::path out;
  std::vector<std::filesystem::path> calib_roots;
  std::optional<std::filesystem::path> config, ontology;
  std::optional<std::string> grid;
  std::optional<std::string> mode, vote, trim, voxelize, occupy_points, unlabelled_points, normals;
  std::optional<size_t> hold_out_every;
  std::optional<int> k, window, depth_ground, depth_non_ground, depth_single, min_piece_faces;
  std::optional<double> memory_cap_gb, trim_distance_ground, trim_distance_non_ground;
  std::optional<double> cell_ground, cell_non_ground, cell_single, cell_own_mesh, tile, tile_margin, tile_non_ground;
  bool save_intermediate = false, quiet = false, no_overwrite = false, no_masks = false;
  std::optional<std::string> shard;
  std::optional<std::filesystem::path> merge;
  bool plan = false;
  std::optional<size_t> shards;  // --plan: how many parts to cut the run into
  std::string command;           // this run's command line, less --shard (for --merge's redo list)
};

GtConfig make_config(const GenerateOptions& o) {
  GtConfig c = o.config ? GtConfig::from_yaml_file(*o.config) : GtConfig{};
  if (o.grid) c.grid = grid_from(o.grid);
  if (o.mode) c.mode = parse_mode(*o.mode);
  if (o.vote) c.vote = parse_vote(*o.vote);
  if (o.trim) c.trim = *o.trim;
  if (o.voxelize) c.voxelize = *o.voxelize == "vertices" ? VoxelizeMode::Vertices : VoxelizeMode::Faces;
  if (o.k) c.k = *o.k;
  if (o.window) c.window = *o.window;
  // A depth asked for is the depth used, unless its cell is given too (below).
  if (o.depth_ground) c.use_depth_ground(*o.depth_ground);
  if (o.depth_non_ground) c.use_depth_non_ground(*o.depth_non_ground);
  if (o.depth_single) c.use_depth_single(*o.depth_single);
  if (o.cell_ground) c.cell_ground = *o.cell_ground;
  if (o.cell_non_ground) c.cell_non_ground = *o.cell_non_ground;
  if (o.cell_single) c.cell_single = *o.cell_single;
  if (o.cell_own_mesh) c.cell_own_mesh = *o.cell_own_mesh;
  if (o.tile) c.tile = *o.tile;
  if (o.tile_margin) c.tile_margin = *o.tile_margin;
  if (o.tile_non_ground) c.tile_non_ground = *o.tile_non_ground;
  if (o.occupy_points) c.occupy_points = *o.occupy_points;
  if (o.unlabelled_points) c.unlabelled_points = *o.unlabelled_points;
  if (o.normals) c.normals = *o.normals;
  if (o.memory_cap_gb) c.memory_cap_gb = *o.memory_cap_gb;
  if (o.trim_distance_ground) c.trim_distance_ground = *o.trim_distance_ground;
  if (o.trim_distance_non_ground) c.trim_distance_non_ground = *o.trim_distance_non_ground;
  if (o.min_piece_faces) c.min_piece_faces = *o.min_piece_faces;
  if (o.hold_out_every) c.hold_out_every = *o.hold_out_every;
  if (o.no_masks) c.masks = false;
  c.save_intermediate = o.save_intermediate;
  return c;
}

// "grass 1,204, tree 310, ..., ignore 12": what the window's scans were written with.
std::string voxels_by_class(const WindowReport& w, const Ontology& ontology) {
  std::string out;
  for (const auto& [id, count] : w.voxels_by_class) {
    const OccupancyClass* cls = ontology.find_occupancy(static_cast<uint8_t>(id));
    out += (out.empty() ? "" : ", ") + (cls ? cls->name : std::to_string(id)) + " " + std::to_string(count);
  }
  return out;
}

void print_windows(const GenerateReport& r, const GtConfig& config, const Ontology& ontology) {
  for (const auto& w : r.windows) {
    std::printf("window %zu-%zu: %zu points (%zu raw), %zu ground / %zu non-ground, %zu faces, peak %.2f GB\n", w.first,
                w.last - 1, w.points, w.raw_points, w.ground_points, w.non_ground_points, w.faces, w.peak_rss_gb);
    std::printf("  unlabelled returns     %zu in the window's grids (unlabelled_points: %s)\n", w.unlabelled_points,
                config.unlabelled_points.c_str());
    if (!w.voxels_by_class.empty()) std::printf("  voxels written         %s\n", voxels_by_class(w, ontology).c_str());
    for (const auto& [mask, what] : w.masks) std::printf("  %-22s %s\n", mask.c_str(), what.c_str());
    for (const auto& [mesh, depth] : w.depths) {
      const auto tiles = w.tiles.find(mesh);
      const size_t count = tiles == w.tiles.end() ? 1 : tiles->second;
      const auto points = w.surface_points.find(mesh);
      std::printf("  %-22s depth %d, finest cell %.3f m, %zu points%s\n", mesh.c_str(), depth.first, depth.second,
                  points == w.surface_points.end() ? size_t{0} : points->second,
                  count > 1 ? (" (deepest of " + std::to_string(count) + " tiles)").c_str() : "");
    }
    for (const auto& [mesh, points] : w.meshes_skipped)
      std::printf("  %-22s not reconstructed: %zu points, fewer than %zu\n", mesh.c_str(), points, kFewestSurfacePoints);
    for (const auto& [stage, seconds] : w.seconds) std::printf("  %-22s %8.2f s\n", stage.c_str(), seconds);
  }
}

void print_totals(const GenerateReport& r) {
  if (r.scans_rewritten_other_config > 0)
    std::printf("%zu scans held another config's output and were rewritten\n", r.scans_rewritten_other_config);
  if (r.scans_kept_edited > 0)
    std::printf("%zu hand-edited scans kept as they are (they have a _provenance.npz)\n", r.scans_kept_edited);
  std::printf("%zu scans written, %zu skipped (already done or hand-edited), %.1f s: %.2f scans/s; vote %.2f M voxels/s\n",
              r.scans_written, r.scans_skipped, r.seconds, r.scans_written / std::max(r.seconds, 1e-9),
              r.voxels_voted / std::max(r.vote_seconds, 1e-9) / 1e6);
}

void print_dataset(const DatasetGenerateReport& r) {
  std::printf("\n%-10s %8s %8s %8s %8s %10s %8s\n", "sequence", "selected", "written", "skipped", "windows", "seconds",
              "scans/s");
  size_t selected = 0, written = 0, skipped = 0;
  for (const auto& s : r.sequences) {
    const auto& g = s.report;
    std::printf("%-10s %8zu %8zu %8zu %8zu %10.1f %8.2f\n", s.name.c_str(), s.scans_selected, g.scans_written,
                g.scans_skipped, g.windows.size(), g.seconds, g.scans_written / std::max(g.seconds, 1e-9));
    selected += s.scans_selected;
    written += g.scans_written;
    skipped += g.scans_skipped;
  }
  std::printf("%-10s %8zu %8zu %8zu %8s %10.1f %8.2f\n", "total", selected, written, skipped, "", r.seconds,
              written / std::max(r.seconds, 1e-9));
}

void print_plan(const RunPlan& plan) {
  std::printf("%-10s %-13s %6s %12s %9s %8s %6s\n", "sequence", "window", "scans", "raw points", "est. s", "est. GB", "part");
  for (const auto& w : plan.windows)
    std::printf("%-10s %6zu-%-6zu %6zu %12.0f %9.1f %8.2f %6zu\n", w.sequence.empty() ? "-" : w.sequence.c_str(), w.first,
                w.last - 1, w.frames.size(), w.raw_points, w.seconds, w.memory_gb, w.shard);
  double longest = 0;
  for (size_t s = 0; s < plan.shards; ++s) longest = std::max(longest, plan.shard_seconds(s));
  std::printf("%zu windows, %.0f s in all on one machine; %zu parts: the longest %.0f s; peak memory per part %.2f GB\n",
              plan.windows.size(), plan.seconds(), plan.shards, longest, plan.peak_memory_gb());
  std::printf("projected wall time, one part per machine like the one the cost model was measured on (2 cores):\n");
  for (size_t nodes : {size_t{1}, size_t{10}, size_t{100}}) {
    std::vector<double> load(nodes, 0.0);
    std::vector<double> costs;
    for (const auto& w : plan.windows) costs.push_back(w.seconds);
    std::sort(costs.begin(), costs.end(), std::greater<>());
    for (double cost : costs) *std::min_element(load.begin(), load.end()) += cost;
    std::printf("  %4zu machines: %8.0f s (%.2f h)\n", nodes, *std::max_element(load.begin(), load.end()),
                *std::max_element(load.begin(), load.end()) / 3600);
  }
}

void run_merge(const std::filesystem::path& out) {
  const MergeReport r = merge_shards(out);
  std::printf("%zu of %zu parts recorded; %zu of %zu windows complete, %zu of %zu scans done\n", r.parts_found, r.shards,
              r.windows_complete, r.windows, r.scans_done, r.scans);
  if (r.complete()) {
    std::printf("merged: %s/manifest.json written\n", out.string().c_str());
    return;
  }
  for (const auto& m : r.missing) std::printf("missing: %s\n", m.c_str());
  for (const auto& c : r.redo_commands) std::printf("redo: %s\n", c.c_str());
  throw wildocc::Error(std::to_string(r.windows - r.windows_complete) + " windows are not complete; run the commands above, then --merge again");
}

void run_shard(const GenerateOptions& o, const GtConfig& config, const DatasetSelection& d, const Ontology& ontology, Shard shard) {
  TerminalProgress progress(!o.quiet);
  const OnConfigChange on_change = o.no_overwrite ? OnConfigChange::Refuse : OnConfigChange::Rewrite;
  const ShardReport r = generate_shard(d, o.out, config, ontology, shard, progress, on_change, o.command);
  GenerateReport g;
  g.windows = r.windows;
  print_windows(g, config, ontology);
  std::printf("part %zu of %zu: %zu windows, %zu scans written, %zu skipped, %.1f s\n", shard.index, shard.count,
              r.windows_planned, r.scans_written, r.scans_skipped, r.seconds);
}

void run(const GenerateOptions& o) {
  if (o.merge) {
    if (!o.input.empty()) throw wildocc::Error("--merge OUT takes no INPUT: the parts under OUT/parts record it");
    run_merge(*o.merge);
    return;
  }
  if (o.input.empty() || o.out.empty()) throw wildocc::Error("generate needs INPUT and --out (or --merge OUT)");
  const GtConfig config = make_config(o);
  const DatasetSelection d = select_dataset(o.input, {o.calib_roots});
  const Ontology& ontology = ontology_from(o.ontology);
  std::optional<Shard> shard = o.shard ? parse_shard(*o.shard) : shard_from_environment();
  if (o.plan) {
    print_plan(plan_run(d, config, ontology, o.shards.value_or(shard ? shard->count : 1)));
    return;
  }
  if (shard) {
    run_shard(o, config, d, ontology, *shard);
    return;
  }
  TerminalProgress progress(!o.quiet);
  const OnConfigChange on_change = o.no_overwrite ? OnConfigChange::Refuse : OnConfigChange::Rewrite;
  if (d.whole_root) {
    const DatasetGenerateReport r = generate_dataset(d, o.out, config, ontology, progress, on_change);
    for (const auto& s : r.sequences) {
      std::printf("%s:\n", s.name.c_str());
      print_windows(s.report, config, ontology);
    }
    print_dataset(r);
    return;
  }
  const Sequence seq = d.open(0, ontology);
  d.scans_of(0, seq);  // a split naming a frame the sequence lacks is an error before any work
  const GenerateReport r = generate_ground_truth(seq, o.out, config, progress, std::nullopt, d.sequences[0].frames, on_change);
  print_windows(r, config, seq.ontology());
  print_totals(r);
}
}  // namespace

// This run's command line less any --shard, quoted for a shell: the redo
// command --merge prints for a part that did not finish.
std::string command_without_shard(int argc, char** argv) {
  std::string command;
  for (int i = 0; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--shard") {
      ++i;
      continue;
    }
    if (arg.rfind("--shard=", 0) == 0) continue;
    const bool plain = arg.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789@%+=:,./_-") == std::string::npos;
    std::string quoted = "'";
    for (char ch : arg) quoted += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
    command += (command.empty() ? "" : " ") + (plain && !arg.empty() ? arg : quoted + "'");
  }
  return command;
}

void add_generate(CLI::App& app, int argc, char** argv) {
  auto o = std::make_shared<GenerateOptions>();
  o->command = command_without_shard(argc, argv);
  auto* cmd = app.add_subcommand("generate", "Generate occupancy ground truth for every scan of a sequence (WildOcc pipeline)");
  cmd->add_option("INPUT", o->input, "sequence folder or dataset root, either [@split] (e.g. Rellis-3D@pt_test.lst)");
  cmd->add_option("--out", o->out, "output folder (one NNNNNN.npy per scan; OUT/<seq>/ for a dataset root)");
  cmd->add_option("--shard", o->shard,
                  "do part I of N of the run's windows (default: SLURM_ARRAY_TASK_ID of SLURM_ARRAY_TASK_COUNT when set)");
  cmd->add_flag("--plan", o->plan, "print the windows, their scans, estimated time and memory and their parts; generate nothing");
  cmd->add_option("--shards", o->shards, "--plan: cut the run into this many parts (default: --shard's N, else 1)")
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--merge", o->merge, "check that every part of a sharded run into OUT is done and write its manifests")
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--calib-root", o->calib_roots, "also look for calibration in DIR/<seq>/ (repeatable)")
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--config", o->config, "pipeline YAML (resources/configs/generate.yaml: the defaults; generate-paper-depths.yaml: the paper's depths 8 / 10)")->check(CLI::ExistingFile);
  cmd->add_option("--mode", o->mode, "c2f: coarse ground + fine non-ground Poisson; single: one whole-scene Poisson")
      ->check(CLI::IsMember({"c2f", "single"}));
  cmd->add_option("--vote", o->vote, "knn: majority of the k nearest labelled points; nearest: the nearest one; in_voxel: those of the k inside the voxel when 3 or more are")
      ->check(CLI::IsMember({"knn", "nearest", "in_voxel"}));
  cmd->add_option("--k", o->k, "neighbours in the vote (default 15)")->check(CLI::PositiveNumber);
  cmd->add_option("--window", o->window, "scans reconstructed at once (default 400)")->check(CLI::PositiveNumber);
  cmd->add_flag("--no-masks", o->no_masks,
                "write no NNNNNN_masks.npz (mask_lidar: the voxels the window's LiDAR rays passed through or ended in; "
                "mask_camera: those the scan's camera saw up to the first occupied one)");
  cmd->add_option("--hold-out-every", o->hold_out_every,
                  "keep every N-th scan of each window (its scans N-1, 2N-1, ...) out of the aggregation, its grid still "
                  "written, for eval --lidar --held-out (N >= 2; default 0: none)");
  cmd->add_option("--depth-ground", o->depth_ground, "Poisson depth of the coarse ground mesh (the paper: 8; replaces the default --cell-ground)")->check(CLI::Range(4, 14));
  cmd->add_option("--depth-non-ground", o->depth_non_ground, "Poisson depth of the fine non-ground mesh (the paper: 13, measured: 10; replaces the default --cell-non-ground)")->check(CLI::Range(4, 14));
  cmd->add_option("--depth-single", o->depth_single, "Poisson depth in single mode (default 10)")->check(CLI::Range(4, 14));
  // Resolution by size: the depth follows the window's extent (docs/ground-truth-pipeline.md).
  cmd->add_option("--cell-ground", o->cell_ground, "finest Poisson cell of the ground mesh, metres: the depth follows the extent (default 0.15)")
      ->check(CLI::Range(0.001, 10.0));
  cmd->add_option("--cell-non-ground", o->cell_non_ground, "finest Poisson cell of the non-ground meshes, metres (default 0.08)")
      ->check(CLI::Range(0.001, 10.0));
  cmd->add_option("--cell-own-mesh", o->cell_own_mesh, "finest Poisson cell of the own_mesh_classes meshes (the trees), metres (default 0.12)")
      ->check(CLI::Range(0.001, 10.0));
  cmd->add_option("--cell-single", o->cell_single, "finest Poisson cell in single mode, metres (replaces --depth-single)")
      ->check(CLI::Range(0.001, 10.0));
  cmd->add_option("--tile", o->tile, "reconstruct each mesh in square XY tiles of this side, metres (default: one mesh)")
      ->check(CLI::Range(1.0, 100000.0));
  cmd->add_option("--tile-non-ground", o->tile_non_ground, "reconstruct the non-ground mesh alone in square XY tiles of this side, metres (instead of --tile)")
      ->check(CLI::Range(1.0, 100000.0));
  cmd->add_option("--tile-margin", o->tile_margin, "points of the neighbouring tiles each tile sees, metres (default 3)")
      ->check(CLI::Range(0.0, 100.0));
  cmd->add_option("--occupy-points", o->occupy_points, "also occupy the voxels holding a window point: none (the paper), non_ground or all (default all)")
      ->check(CLI::IsMember({"none", "non_ground", "all"}));
  cmd->add_option("--unlabelled-points", o->unlabelled_points,
                  "returns of an ignore class (void, sky): drop (left out; the default), geometry (meshes only, the vote skips "
                  "them), vote (meshes and vote; a voxel ignore wins is written 255)")
      ->check(CLI::IsMember({"geometry", "drop", "vote"}));
  cmd->add_option("--normals", o->normals, "normal estimation: knn (the window's nearest points) or range_image (each scan's beam and column neighbours; default knn)")
      ->check(CLI::IsMember({"knn", "range_image"}));
  cmd->add_option("--trim", o->trim, "mesh trimming (default both)")->check(CLI::IsMember({"distance", "density", "both", "none"}));
  cmd->add_option("--trim-distance-ground", o->trim_distance_ground, "drop ground faces farther than this from every point (m)");
  cmd->add_option("--trim-distance-non-ground", o->trim_distance_non_ground, "the same for non-ground and single meshes (m)");
  cmd->add_option("--min-piece-faces", o->min_piece_faces,
                  "after trimming, drop mesh pieces of fewer faces than this (default 50; 0 keeps every piece)")
      ->check(CLI::Range(0, 1000000));
  cmd->add_option("--voxelize", o->voxelize, "faces: exact rasterization; vertices: SurroundOcc's binning")
      ->check(CLI::IsMember({"faces", "vertices"}));
  cmd->add_option("--memory-cap-gb", o->memory_cap_gb, "refuse a Poisson run estimated above this (default 70 % of free memory)");
  cmd->add_option("--grid", o->grid, kGridHelp);
  cmd->add_option("--ontology", o->ontology, "ontology YAML")->check(CLI::ExistingFile);
  cmd->add_flag("--save-intermediate", o->save_intermediate, "write the aggregated cloud and the meshes as PLY");
  cmd->add_flag("--no-overwrite", o->no_overwrite,
                "refuse to replace scans another config wrote (default: rewrite them; scans of this config are skipped)");
  cmd->add_flag("-q,--quiet", o->quiet, "no progress bar");
  cmd->callback([o] { run(*o); });
}

}  // namespace wildocc::cli
