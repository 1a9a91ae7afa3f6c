// wildocc train / infer / baseline: OFFOcc (paper §IV) on LibTorch.
#include <cstdio>
#include <functional>
#include <optional>
#include <set>

#include "app/cli/commands.h"
#include "app/cli/offocc_commands.h"
#include "core/formats/occupancy_convert.h"
#include "core/formats/output_folder.h"
#include "core/common/error.h"
#include "core/common/progress.h"

#ifdef WILDOCC_HAVE_TORCH
#include "core/offocc/distributed.h"
#include "core/offocc/baselines.h"
#include "core/offocc/offocc_engine.h"
#include "core/offocc/torchscript_model.h"
#include "core/metrics/evaluate.h"
#include "core/metrics/seed_spread.h"
#include "core/ontology/ontology.h"
#endif

namespace wildocc::cli {

#ifdef WILDOCC_HAVE_TORCH
namespace {
// `labels_format`: read every labels folder so (--labels-format), whatever its grid.yaml says.
std::vector<DataSource> sources(const std::vector<std::string>& texts,
                                const std::optional<std::string>& labels_format = std::nullopt) {
  std::vector<DataSource> out;
  for (const auto& t : texts)
    for (DataSource& s : DataSource::parse_all(t)) {
      if (labels_format) s.labels_format = parse_format(*labels_format);
      out.push_back(std::move(s));
    }
  return out;
}

// OUT for one sequence, OUT/<seq>/ for each sequence of a dataset root.
std::filesystem::path output_for(const DataSource& source, const std::filesystem::path& out) {
  return source.from_root ? out / source.name : out;
}

// Every folder the sources will be written to, claimed before any work
// (output_folder.h): a refusal comes before a minute of learning, and
// before the first sequence of a root is written.
std::vector<FolderLock> claim_outputs(const std::vector<DataSource>& sources, const std::filesystem::path& out,
                                      const std::string& program, bool force) {
  std::vector<FolderLock> locks;
  for (const DataSource& source : sources) locks.push_back(claim_output_folder(output_for(source, out), program, force));
  return locks;
}

struct TrainCli {
  std::vector<std::string> train, val;
  std::string modality = "lidar", config = "tiny", out;
  std::optional<std::string> teacher, camera, init, labels_format;
  std::optional<int> resnet;
  std::optional<int> epochs, batch;
  bool no_distill = false, no_temporal = false, no_lidar_skip = false, no_learned_copy_start = false, no_ego_prior = false,
       depth_prior = false, no_depth_learning = false;
  bool no_calibrate = false, resume = false, quiet = false, force = false;
  int threads = 0;
  unsigned seed = 1;
  std::optional<double> class_weight_power, depth_step, depth_max, lr, correction_gain;
  size_t max_train = 0, max_val = 0;
};

void run_train(const TrainCli& o) {
  TrainOptions t;
  t.config = OffoccConfig::named(o.config);
  if (o.epochs) t.config.epochs = *o.epochs;
  if (o.batch) t.config.batch = *o.batch;
  if (o.no_temporal) t.config.temporal = false;
  if (o.no_lidar_skip) t.config.lidar_skip = false;
  if (o.no_learned_copy_start) t.config.learned_copy_start = false;
  if (o.no_ego_prior) t.config.camera_ego_prior = false;
  if (o.depth_prior || o.no_depth_learning) t.config.camera_depth_prior = true;
  if (o.no_depth_learning) t.config.camera_learn_depth = false;
  t.seed = o.seed;
  if (o.class_weight_power) t.config.class_weight_power = *o.class_weight_power;
  if (o.resnet) t.config.resnet_depth = *o.resnet;
  if (o.depth_step) t.config.depth_step = *o.depth_step;
  if (o.depth_max) t.config.depth_max = *o.depth_max;
  if (o.lr) t.config.lr = *o.lr;
  if (o.correction_gain) t.config.camera_correction_gain = *o.correction_gain;
  t.config = OffoccConfig::from_json(t.config.to_json());  // the checkpoint's own checks: refuse what it would
  if (o.init) t.init = std::filesystem::path(*o.init);
  t.modality = parse_modality(o.modality);
  t.train = sources(o.train, o.labels_format);
  t.val = sources(o.val, o.labels_format);
  t.out = o.out;
  if (o.teacher) t.teacher = std::filesystem::path(*o.teacher);
  if (o.camera) t.camera = std::filesystem::path(*o.camera);
  t.distill = !o.no_distill;
  t.calibrate = !o.no_calibrate;
  t.resume = o.resume;
  t.threads = o.threads;
  t.max_train_scans = o.max_train;
  t.max_val_scans = o.max_val;
  // In a multi-process run only rank 0 draws progress and the table, and
  // only it writes the checkpoint: it alone holds the folder.
  const bool lead = distributed_rank() == 0;
  std::optional<FolderLock> lock;
  if (lead) lock = claim_output_folder(t.out, "wildocc train", o.force);
  TerminalProgress progress(!o.quiet && lead);
  const TrainReport r = train_offocc(t, progress);
  if (r.world > 1) {
    std::printf("rank %d of %d parameter checksum %016llx\n", r.rank, r.world, static_cast<unsigned long long>(r.parameter_checksum));
    std::fflush(stdout);
    if (!lead) return;
  }
  std::printf("epoch  loss     ce       lovasz   depth    distill  val loss  val depth  val IoU  val mIoU  seconds\n");
  if (r.initial_val.scans > 0)  // the untrained model: what training improved on
    std::printf("%5d  %7s  %7s  %7s  %7s  %7s  %7.4f   %7.4f    %6.2f   %6.2f   %7s\n", 0, "", "", "", "", "", r.initial_val.loss,
                r.initial_val.depth_loss, 100 * r.initial_val.iou, 100 * r.initial_val.miou, "");
  for (const auto& e : r.epochs)
    std::printf("%5d  %7.4f  %7.4f  %7.4f  %7.4f  %7.4f  %7.4f   %7.4f    %6.2f   %6.2f   %7.1f\n", e.epoch, e.loss, e.ce, e.lovasz,
                e.depth, e.distill, e.val_loss, e.val_depth, 100 * e.val_iou, 100 * e.val_miou, e.seconds);
  std::printf("checkpoint: %s (log.csv, curves.png)\n", r.checkpoint.c_str());
}

struct AblationRow {
  std::string key, name;
  std::vector<double> iou, miou;  // per seed
};

std::pair<double, double> score_folder(const DataSource& val, const std::filesystem::path& pred, Progress& progress) {
  EvalOptions options;
  options.grid = GridSpec::paper_default();
  const EvalResult e = evaluate_folders(*val.labels, pred, options, Ontology::default_ontology(), progress);
  return {e.matrix.geometry_iou(), e.matrix.miou(Ontology::default_ontology().evaluated_ids())};
}

// The trivial baselines: the LiDAR copy (grass, and with labels learned from
// the training data) for the LiDAR rows, the ego-frame prior for the camera's.
std::vector<AblationRow> baseline_rows(const TrainCli& a, const DataSource& val, Progress& progress) {
  const GridSpec grid = GridSpec::paper_default();
  const std::filesystem::path out = a.out;
  const LidarCopyRule rule = learn_lidar_copy_rule(sources(a.train), grid, a.max_train, 8, progress);
  std::vector<AblationRow> rows;
  for (const LidarCopyRule* r : {static_cast<const LidarCopyRule*>(nullptr), &rule}) {
    const std::filesystem::path pred = out / (r ? "copy_learned_pred" : "copy_grass_pred");
    write_lidar_copy(val, r, grid, pred, progress);
    const auto [iou, miou] = score_folder(val, pred, progress);
    rows.push_back({r ? "copy_learned" : "copy_grass", r ? "LiDAR copy (learned labels)" : "LiDAR copy (grass)", {iou}, {miou}});
  }
  write_ego_prior(val, learn_ego_prior(sources(a.train), grid, a.max_train, progress), grid, out / "prior_pred");
  const auto [iou, miou] = score_folder(val, out / "prior_pred", progress);
  rows.push_back({"prior", "ego prior (no sensor)", {iou}, {miou}});
  return rows;
}

// The ablation's models, in training order: a row's teacher and camera
// weights come from rows above it, trained with the same seed.
struct AblationSetting {
  const char* key;
  const char* name;
  const char* modality;
  bool temporal = true, distill = false, ego_prior = true;
  const char* teacher = nullptr;  // key of the LiDAR row (distillation, or fusion's LiDAR weights)
  const char* camera = nullptr;   // key of the camera row (fusion)
};
const AblationSetting kAblationSettings[] = {
    {"L_t", "L, temporal", "lidar"},
    {"L_nt", "L, no temporal", "lidar", false},
    {"C_td", "C, temporal + distillation", "camera", true, true, true, "L_t"},
    {"C_t", "C, temporal, no distillation", "camera", true, false},
    {"C_td_np", "C, t + d, no ego-prior start", "camera", true, true, false, "L_t"},
    {"M", "M, from L and C (t + d)", "fusion", true, false, true, "L_t", "C_td"},
};

const AblationSetting* ablation_setting(const std::string& key) {
  for (const AblationSetting& s : kAblationSettings)
    if (key == s.key) return &s;
  return nullptr;
}

// The requested rows and the rows they need, in training order.
std::vector<const AblationSetting*> ablation_plan(const std::vector<std::string>& keys) {
  std::set<std::string> wanted;
  std::function<void(const std::string&)> want = [&](const std::string& key) {
    const AblationSetting* s = ablation_setting(key);
    if (!s) throw Error("unknown ablation row '" + key + "'");
    wanted.insert(key);
    if (s->teacher) want(s->teacher);
    if (s->camera) want(s->camera);
  };
  for (const std::string& key : keys) want(key);
  std::vector<const AblationSetting*> plan;
  for (const AblationSetting& s : kAblationSettings)
    if (wanted.count(s.key)) plan.push_back(&s);
  return plan;
}

void print_ablation(const std::vector<AblationRow>& rows, const std::string& config, int seeds) {
  std::printf("\n%-32s %16s %16s   %s\n", ("ablation (" + config + ", " + std::to_string(seeds) + " seed" + (seeds > 1 ? "s" : "") + ")").c_str(),
              "IoU", "mIoU", "per seed IoU / mIoU");
  for (const AblationRow& r : rows) {
    std::string per_seed;
    for (size_t n = 0; r.iou.size() > 1 && n < r.iou.size(); ++n) {
      char one[32];
      std::snprintf(one, sizeof one, " %.2f/%.2f", 100 * r.iou[n], 100 * r.miou[n]);
      per_seed += one;
    }
    std::printf("%-32s %16s %16s  %s\n", r.name.c_str(), format_spread(seed_spread(r.iou), 100).c_str(),
                format_spread(seed_spread(r.miou), 100).c_str(), per_seed.c_str());
  }
  // Which differences are larger than the seeds' scatter: each model against
  // its trivial baseline, and each ablation against the row it changes.
  const auto row = [&](const std::string& key) -> const AblationRow* {
    for (const AblationRow& r : rows)
      if (r.key == key) return &r;
    return nullptr;
  };
  const auto compare = [&](const std::string& xkey, const std::string& ykey) {
    const AblationRow *x = row(xkey), *y = row(ykey);
    if (!x || !y) return;
    for (const auto& [what, xs, ys] : {std::tuple("IoU", x->iou, y->iou), std::tuple("mIoU", x->miou, y->miou)}) {
      const SeedSpread sx = seed_spread(xs), sy = seed_spread(ys);
      std::printf("  %s vs %s: %s %+.2f (%s)\n", x->name.c_str(), y->name.c_str(), what, 100 * (sx.mean - sy.mean),
                  exceeds_spread(sx, sy) ? "exceeds the spread" : "within the spread");
    }
  };
  std::printf("\n");
  for (const char* key : {"L_t", "L_nt"}) compare(key, "copy_learned");
  for (const char* key : {"C_td", "C_t", "C_td_np"}) compare(key, "prior");
  compare("L_t", "L_nt");
  compare("C_td", "C_t");
  compare("C_td", "C_td_np");
  compare("M", "L_t");
}

void run_ablate(const TrainCli& a, int seeds, const std::vector<std::string>& keys) {
  const std::filesystem::path out = a.out;
  const std::vector<const AblationSetting*> plan = ablation_plan(keys);
  const DataSource val = DataSource::parse(a.val.front());
  TerminalProgress progress(!a.quiet);
  std::vector<AblationRow> rows = baseline_rows(a, val, progress);
  const auto folder = [&](const char* key, const std::string& suffix) { return (out / key).string() + suffix; };
  for (const AblationSetting* s : plan) {
    AblationRow row{s->key, s->name, {}, {}};
    for (int seed = 1; seed <= seeds; ++seed) {
      const std::string suffix = seeds > 1 ? "_s" + std::to_string(seed) : "";
      TrainCli t = a;
      t.modality = s->modality;
      t.no_temporal = !s->temporal;
      t.no_distill = !s->distill;
      t.no_ego_prior = !s->ego_prior;
      t.seed = static_cast<unsigned>(seed);
      t.out = folder(s->key, suffix);
      if (s->teacher) t.teacher = folder(s->teacher, suffix);
      if (s->camera) t.camera = folder(s->camera, suffix);
      t.quiet = true;
      run_train(t);
      const std::filesystem::path pred = t.out + "_pred";
      infer_offocc(t.out, val, pred, progress, a.threads);
      const auto [iou, miou] = score_folder(val, pred, progress);
      row.iou.push_back(iou);
      row.miou.push_back(miou);
    }
    rows.push_back(std::move(row));
  }
  print_ablation(rows, a.config, seeds);
}
}  // namespace
#endif

void add_offocc(CLI::App& app) {
#ifdef WILDOCC_HAVE_TORCH
  auto t = std::make_shared<TrainCli>();
  auto* train = app.add_subcommand("train", offocc_description("train"));
  train->add_option("--labels-format", t->labels_format, "read the labels folders as wildocc or wildocc-v1 (default: their grid.yaml)")
      ->check(CLI::IsMember({"wildocc", "wildocc-v1"}));
  train->add_option("--train", t->train, "training data: SEQ|ROOT[@split]:LABELS, e.g. Rellis-3D@pt_train.lst:generated (repeatable)")->required();
  train->add_option("--val", t->val, "validation data: SEQ|ROOT[@split]:LABELS (repeatable)");
  train->add_option("--modality", t->modality, "lidar, camera or fusion")->check(CLI::IsMember({"lidar", "camera", "fusion"}));
  train->add_option("--config", t->config, "paper or tiny")->check(CLI::IsMember({"paper", "tiny"}));
  train->add_option("--out", t->out, "checkpoint folder")->required();
  train->add_option("--teacher", t->teacher, "LiDAR checkpoint: frozen teacher (camera) or LiDAR weights (fusion)");
  train->add_option("--camera", t->camera, "camera checkpoint: camera weights (fusion)");
  train->add_option("--init", t->init, "a checkpoint whose matching parameters initialise the model (your own weights)");
  train->add_option("--resnet", t->resnet, "camera backbone depth: 18, 50 or 101")->check(CLI::IsMember({18, 50, 101}));
  train->add_option("--epochs", t->epochs, "override the config's epochs");
  train->add_option("--batch", t->batch, "override the config's batch size");
  train->add_flag("--no-distill", t->no_distill, "camera: no distillation (ablation)");
  train->add_flag("--no-temporal", t->no_temporal, "no spatio-temporal alignment (ablation)");
  train->add_flag("--no-lidar-skip", t->no_lidar_skip, "no full-resolution LiDAR path to the logits (ablation)");
  train->add_flag("--no-learned-copy-start", t->no_learned_copy_start,
                  "start the LiDAR skip's per-layer offsets at 0, not at the training labels' log-frequencies (ablation)");
  train->add_flag("--no-ego-prior", t->no_ego_prior, "camera: no per-voxel offsets started at the ego prior (ablation)");
  train->add_flag("--depth-prior", t->depth_prior,
                  "camera: per-pixel depth offsets started at the training scans' depth distribution (docs/offocc.md)");
  train->add_flag("--no-depth-learning", t->no_depth_learning,
                  "camera: lift with that distribution only (implies --depth-prior); the image does not change it");
  train->add_flag("--no-calibrate", t->no_calibrate,
                  "camera: keep the ego prior's decision threshold, do not choose it again on the training scans after each epoch (ablation)");
  train->add_option("--depth-step", t->depth_step, "camera: depth bins' width, metres (override the config's)")->check(CLI::Range(0.05, 10.0));
  train->add_option("--depth-max", t->depth_max, "camera: the last depth bin's far end, metres (override the config's)")->check(CLI::Range(1.0, 500.0));
  train->add_option("--correction-gain", t->correction_gain,
                    "camera: scale of the image's correction to the ego prior, logits = prior + G · head (docs/offocc.md)")
      ->check(CLI::Range(0.01, 1000.0));
  train->add_option("--lr", t->lr, "AdamW learning rate (override the config's: 1e-3 tiny, 3e-4 paper)")->check(CLI::Range(1e-7, 1.0));
  train->add_option("--seed", t->seed, "seed of the weights' initialisation and the scan order");
  train->add_option("--class-weight-power", t->class_weight_power, "cross-entropy class weights (1/ln(1.02+f))^P (1: the usual, 0: none)")
      ->check(CLI::Range(0.0, 4.0));
  train->add_flag("--resume", t->resume, "continue from the checkpoint in --out");
  train->add_flag("--force", t->force, "write the checkpoint into --out even when it holds scans edited by hand in the studio");
  train->add_option("--max-train-scans", t->max_train, "scans per epoch (0: all)");
  train->add_option("--max-val-scans", t->max_val, "validation scans (0: all)");
  train->add_flag("--quiet", t->quiet, "no progress bar");
  train->callback([t] { run_train(*t); });

  struct InferCli {
    std::string checkpoint, sequence, out, format = "wildocc";
    int threads = 0;
    bool torchscript = false, quiet = false, force = false;
  };
  auto i = std::make_shared<InferCli>();
  auto* infer = app.add_subcommand("infer", offocc_description("infer"));
  infer->add_option("CKPT", i->checkpoint, "checkpoint folder, or MODEL.pt with --torchscript")->required();
  infer->add_option("SEQ", i->sequence, "sequence folder or dataset root, either [@split] (a root writes OUT/<seq>/)")->required();
  infer->add_option("--out", i->out, "folder for NNNNNN.npy predictions")->required();
  infer->add_option("--format", i->format, "write the predictions as wildocc or wildocc-v1 (the published labels' layout)")
      ->check(CLI::IsMember({"wildocc", "wildocc-v1"}))->capture_default_str();
  infer->add_flag("--torchscript", i->torchscript, "CKPT is a TorchScript model (docs/offocc.md: the contract)");
  infer->add_flag("--quiet", i->quiet, "no progress bar");
  infer->add_flag("--force", i->force, "write even where --out holds scans edited by hand in the studio (NNNNNN_provenance.npz)");
  infer->callback([i] {
    TerminalProgress progress(!i->quiet);
    const std::vector<DataSource> all = DataSource::parse_all(i->sequence);
    const std::vector<FolderLock> held = claim_outputs(all, i->out, "wildocc infer", i->force);
    for (const DataSource& source : all) {
      const std::filesystem::path out = output_for(source, i->out);
      const InferReport r = i->torchscript ? infer_torchscript(i->checkpoint, source, out, progress, i->threads)
                                           : infer_offocc(i->checkpoint, source, out, progress, i->threads);
      if (i->format == "wildocc-v1") {
        // The engine writes our format; the one converter turns it into the published layout in place.
        OccupancyConversion to_v1;
        to_v1.to = OccupancyFormat::WildOccV1;
        SilentProgress quiet;
        convert_occupancy(out, out, to_v1, Ontology::default_ontology(), quiet);
      }
      std::printf("%zu scans predicted into %s (%s): %.1f ms per scan (forward), peak RSS %.2f GB\n", r.scans,
                  out.c_str(), i->format.c_str(), r.mean_ms, r.peak_rss_gb);
    }
  });

  struct BaselineCli {
    std::string kind, sequence, out;
    std::vector<std::string> train;
    size_t max_train = 0;
    int intensity_bins = 8;
    bool quiet = false, force = false;
  };
  auto b = std::make_shared<BaselineCli>();
  auto* baseline = app.add_subcommand("baseline", offocc_description("baseline"));
  baseline->add_option("KIND", b->kind,
                       "empty; height (per layer the training labels' most frequent class); lidar (occupied wherever the "
                       "input's sweeps hit: grass, or with --train the most frequent training label per height and intensity bin); "
                       "prior (no sensor, what a camera-only model must beat: one ego-frame grid of the training labels' "
                       "occupancy frequency, thresholded for the best training IoU)")
      ->required()
      ->check(CLI::IsMember({"empty", "height", "lidar", "prior"}));
  baseline->add_option("SEQ", b->sequence, "sequence or dataset root to predict, either [@split]")->required();
  baseline->add_option("--train", b->train, "training labels for 'height' and 'prior' (needed) and 'lidar' (optional): SEQ:LABELS (repeatable)");
  baseline->add_option("--out", b->out, "folder for NNNNNN.npy predictions")->required();
  baseline->add_option("--max-train-scans", b->max_train, "lidar, prior: training scans learned from, spread evenly (0: all)");
  baseline->add_option("--intensity-bins", b->intensity_bins, "lidar: intensity bins of the rule (quantiles)")->check(CLI::Range(1, 64));
  baseline->add_flag("--quiet", b->quiet, "no progress bar");
  baseline->add_flag("--force", b->force, "write even where --out holds scans edited by hand in the studio (NNNNNN_provenance.npz)");
  baseline->callback([b] {
    const GridSpec grid = GridSpec::paper_default();
    TerminalProgress progress(!b->quiet);
    const std::vector<DataSource> targets = DataSource::parse_all(b->sequence);
    const std::vector<FolderLock> held = claim_outputs(targets, b->out, "wildocc baseline", b->force);
    std::vector<uint8_t> layers;
    std::optional<LidarCopyRule> rule;
    if (b->kind == "height") {
      if (b->train.empty()) throw Error("baseline height needs --train SEQ:LABELS");
      layers = per_height_majority(sources(b->train), grid);
    }
    if (b->kind == "lidar" && !b->train.empty())
      rule = learn_lidar_copy_rule(sources(b->train), grid, b->max_train, b->intensity_bins, progress);
    std::optional<EgoPrior> prior;
    if (b->kind == "prior") {
      if (b->train.empty()) throw Error("baseline prior needs --train SEQ:LABELS");
      prior = learn_ego_prior(sources(b->train), grid, b->max_train, progress);
      std::printf("ego prior: occupied where the training labels are at least %.3f of the time (training IoU %.2f)\n",
                  prior->threshold, 100 * prior->train_iou);
    }
    const std::string name = b->kind == "lidar" ? (rule ? "LiDAR copy (learned labels)" : "LiDAR copy (grass)") : b->kind;
    for (const DataSource& source : targets) {
      const std::filesystem::path out = output_for(source, b->out);
      const size_t n = b->kind == "lidar"   ? write_lidar_copy(source, rule ? &*rule : nullptr, grid, out, progress)
                       : b->kind == "prior" ? write_ego_prior(source, *prior, grid, out)
                                            : write_baseline(source, layers, grid, out);
      std::printf("%zu scans of the %s baseline written to %s\n", n, name.c_str(), out.c_str());
    }
  });

  // The paper's ablation rows on one command: temporal alignment on/off
  // (LiDAR), distillation and the ego-prior start on/off (camera, from the
  // LiDAR model of the same seed) and the fusion, each trained with seeds 1..N
  // and shown as mean ± sample std, below the strongest trivial baselines of
  // each input (the LiDAR copy, the ego prior).
  auto a = std::make_shared<TrainCli>();
  auto seeds = std::make_shared<int>(1);
  auto rows = std::make_shared<std::vector<std::string>>();
  for (const AblationSetting& s : kAblationSettings) rows->push_back(s.key);
  auto* ablate = app.add_subcommand("ablate", offocc_description("ablate"));
  ablate->add_option("--train", a->train, "training data: SEQ|ROOT[@split]:LABELS, e.g. Rellis-3D@pt_train.lst:generated (repeatable)")->required();
  ablate->add_option("--val", a->val, "evaluation data: SEQ:LABELS (one)")->required()->expected(1);
  ablate->add_option("--config", a->config, "paper or tiny")->check(CLI::IsMember({"paper", "tiny"}));
  ablate->add_option("--out", a->out, "folder for the checkpoints and predictions")->required();
  ablate->add_option("--seeds", *seeds, "train every row with seeds 1..N (the table: mean ± sample std)")->check(CLI::Range(1, 20));
  ablate->add_option("--epochs", a->epochs, "override the config's epochs");
  ablate->add_option("--max-train-scans", a->max_train, "scans per epoch (0: all)");
  ablate->add_option("--max-val-scans", a->max_val, "validation scans during training (0: all)");
  ablate->add_flag("--quiet", a->quiet, "no progress bar");
  ablate->add_option("--rows", *rows, "rows to train (and the rows they need): L_t L_nt C_td C_t C_td_np M")
      ->delimiter(',')
      ->check(CLI::IsMember(*rows))
      ->capture_default_str();
  ablate->callback([a, seeds, rows] { run_ablate(*a, *seeds, *rows); });
#endif
}

}  // namespace wildocc::cli
