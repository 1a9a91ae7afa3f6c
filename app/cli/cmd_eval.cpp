#include <cstdio>

#include "app/cli/commands.h"
#include "core/common/atomic_file.h"
#include "core/common/error.h"
#include "core/common/progress.h"
#include "core/metrics/evaluate.h"
#include "core/metrics/lidar_consistency.h"
#include "core/ontology/ontology.h"
#include "core/rellis/sequence.h"

namespace wildocc::cli {

namespace {
struct EvalCliOptions {
  std::optional<std::filesystem::path> truth, lidar;
  std::vector<std::filesystem::path> predictions;
  std::optional<size_t> window, hold_out_every;
  bool held_out = false;
  std::optional<std::string> truth_format, prediction_format;
  std::string mask;
  std::optional<std::string> grid;
  std::optional<std::filesystem::path> ontology, json, csv, split, sequence, per_scan, plot;
  bool quiet = false, causes = false, allow_missing = false, rayiou = false;
};

// eval --lidar: each --pred folder against the sequence's own LiDAR.
void run_lidar(const EvalCliOptions& o) {
  const Sequence seq = Sequence::open(*o.lidar, ontology_from(o.ontology));
  LidarConsistencyOptions options;
  if (o.prediction_format) options.format = parse_format(*o.prediction_format);
  options.window = o.window;
  options.held_out = o.held_out;
  options.hold_out_every = o.hold_out_every;
  TerminalProgress progress(!o.quiet);
  std::vector<std::pair<std::string, LidarConsistency>> results;
  for (const auto& pred : o.predictions) {
    results.emplace_back(pred.string(), evaluate_lidar_consistency(seq, pred, options, progress));
    std::fputs(format_lidar_table(results.back().second, pred.string(), seq.ontology()).c_str(), stdout);
  }
  if (o.json) write_file_atomically(*o.json, lidar_json(results, seq.ontology()));
}

void run(const EvalCliOptions& o) {
  if (o.lidar) return run_lidar(o);
  if (!o.truth) throw Error("eval: give --gt TRUTH (scored against a truth) or --lidar SEQ (against the sequence's LiDAR)");
  if (o.predictions.size() != 1) throw Error("eval --gt: give one --pred folder");
  if (o.held_out || o.window || o.hold_out_every) throw Error("eval: --held-out, --window and --hold-out-every go with --lidar");
  EvalOptions options;
  if (o.truth_format) options.truth_format = parse_format(*o.truth_format);
  if (o.prediction_format) options.prediction_format = parse_format(*o.prediction_format);
  // "all" or a comma list: every variant in one pass; one name: that mask alone.
  if (o.mask == "all" || o.mask.find(',') != std::string::npos) options.variants = parse_eval_variants(o.mask);
  else if (o.mask == "none") options.variants = parse_eval_variants("none");
  else options.mask = o.mask;
  if (o.causes && !options.variants.empty()) throw Error("eval --causes takes one mask (or none), not a list");
  if (o.sequence && !o.rayiou) throw Error("eval: --seq goes with --rayiou (it places RayIoU's ray origins)");
  options.rayiou = o.rayiou;
  options.sequence = o.sequence;
  options.per_scan = o.per_scan.has_value();
  if (o.split) options.split = *o.split;
  options.allow_missing = o.allow_missing;
  if (o.grid) options.grid = grid_from(o.grid);  // else each folder's grid.yaml (EvalOptions::grid)
  options.causes = o.causes;
  const Ontology& ontology = ontology_from(o.ontology);
  TerminalProgress progress(!o.quiet);
  const DatasetEvalResult result = evaluate_dataset(*o.truth, o.predictions.front(), options, ontology, progress);
  std::fputs(format_dataset_eval_table(result, ontology).c_str(), stdout);
  if (o.json) write_file_atomically(*o.json, dataset_eval_json(result, ontology));
  if (o.csv) write_file_atomically(*o.csv, eval_csv(result.overall, ontology));
  if (o.per_scan) write_file_atomically(*o.per_scan, per_scan_csv(result.overall));
  if (o.plot)
    write_plot("eval", dataset_eval_json(result, ontology), *o.plot,
               o.predictions.front().filename().string() + " against " + o.truth->filename().string());
}
}  // namespace

void add_eval(CLI::App& app) {
  auto o = std::make_shared<EvalCliOptions>();
  auto* cmd = app.add_subcommand("eval", "Score predicted occupancy against ground truth (geometry IoU, per-class IoU, mIoU), "
                                         "or against the sequence's own LiDAR where no truth exists (--lidar)");
  auto* gt = cmd->add_option("--gt", o->truth, "folder of truth grids, or a dataset's (one per sequence: <seq>/ or <seq>/wildocc_truth/)");
  auto* lidar = cmd->add_option("--lidar", o->lidar,
                                "no truth: score each --pred folder against this sequence's own LiDAR (surface recall, "
                                "free-space violation, one score in [0, 1]; docs/ground-truth-pipeline.md)")
                    ->check(CLI::ExistingDirectory);
  gt->excludes(lidar);
  cmd->add_option("--pred", o->predictions, "folder of predicted grids (or one per sequence), paired with the truth by sequence "
                                            "and file stem; with --lidar, one or more folders of the sequence's grids")
      ->required();
  cmd->add_flag("--held-out", o->held_out, "with --lidar: only the scans generate --hold-out-every kept out of the aggregation");
  cmd->add_option("--window", o->window, "with --lidar: scans per window (default: the folder's manifest.json, else 400)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--hold-out-every", o->hold_out_every, "with --lidar --held-out: N of generate --hold-out-every "
                                                         "(default: the folder's manifest.json)");
  const auto formats = CLI::IsMember(format_names());
  cmd->add_option("--gt-format", o->truth_format, "truth format (default: the folder's grid.yaml, else the extension)")->check(formats);
  cmd->add_option("--pred-format", o->prediction_format, "prediction format (default: the folder's grid.yaml, else the extension)")->check(formats);
  cmd->add_option("--mask", o->mask, "score only voxels of this truth mask (e.g. mask_lidar, mask_camera); 'all' scores every "
                                     "variant in one pass (none, lidar, camera, lidar_and_camera), or give a comma list "
                                     "(none,mask_lidar,...); each masked one also reports the voxels outside its mask");
  cmd->add_flag("--rayiou", o->rayiou, "also RayIoU (SparseOcc; the CVPR 2024 challenge's metric) at 1, 2 and 4 m, with query "
                                       "rays from the LiDAR origins of each scan and its neighbours (docs/evaluation.md)");
  cmd->add_option("--seq", o->sequence, "with --rayiou: the sequence whose poses place the neighbours' origins (default: the "
                                        "one holding the truth folder, or named by generate's manifest.json)")
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--per-scan", o->per_scan, "also write one CSV row per scan (each variant's IoU and mIoU, RayIoU, voxel "
                                             "counts), to sort scans by how bad they are");
  cmd->add_option("--split", o->split, "score only the frames of a split list (e.g. ROOT/pt_test.lst); every frame "
                                       "it names needs a truth grid and a prediction")->check(CLI::ExistingFile);
  cmd->add_flag("--allow-missing", o->allow_missing,
                "with --split: leave out (and count) its frames or sequences without a truth grid or a prediction");
  cmd->add_option("--grid", o->grid, "read both folders on this grid: paper, wildocc-v1, wildocc-v2 or a grid YAML file "
                                     "(default: the grid their grid.yaml records, else paper)");
  cmd->add_option("--ontology", o->ontology, "ontology YAML")->check(CLI::ExistingFile);
  cmd->add_flag("--causes", o->causes,
                "attribute every wrong voxel to a cause (missing, unobservable, extra beside / away from a truth surface, "
                "wrong class); the truth must be the synthetic world's (its mask_lidar)");
  cmd->add_option("--json", o->json, "also write the metrics and the confusion matrix as JSON");
  cmd->add_option("--csv", o->csv, "also write the metrics as CSV");
  cmd->add_option("--plot", o->plot, "also draw the per-class IoU bars and the row-normalised confusion matrix as a PNG");
  cmd->add_flag("-q,--quiet", o->quiet, "no progress bar");
  cmd->callback([o] { run(*o); });
}

}  // namespace wildocc::cli
