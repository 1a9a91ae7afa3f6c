#include "core/metrics/evaluate.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/common/error.h"
#include "core/common/progress.h"
#include "core/formats/labels_folder.h"
#include "core/formats/occupancy_convert.h"
#include "core/rellis/dataset.h"
#include "core/synth/synth_sequence.h"
#include "core/ontology/ontology.h"
#include "core/rellis/layout.h"
#include "core/rellis/sequence.h"
#include <fstream>
#include <set>

namespace wildocc {
namespace fs = std::filesystem;

std::vector<EvalVariant> parse_eval_variants(const std::string& list) {
  if (list == "all")
    return {{"none", {}}, {"lidar", {"mask_lidar"}}, {"camera", {"mask_camera"}}, {"lidar_and_camera", {"mask_lidar", "mask_camera"}}};
  std::vector<EvalVariant> variants;
  std::stringstream items(list);
  for (std::string name; std::getline(items, name, ',');) {
    EvalVariant v;
    if (name == "none") v = {"none", {}};
    else if (name == "mask_lidar" || name == "lidar") v = {"lidar", {"mask_lidar"}};
    else if (name == "mask_camera" || name == "camera") v = {"camera", {"mask_camera"}};
    else if (name == "lidar_and_camera" || name == "both" || name == "mask_lidar+mask_camera")
      v = {"lidar_and_camera", {"mask_lidar", "mask_camera"}};
    else if (name.empty() || name == "all") throw Error("--mask: '" + list + "' holds an empty name or 'all' among others");
    else v = {name, {name}};
    for (const EvalVariant& seen : variants)
      if (seen.key == v.key) throw Error("--mask: '" + name + "' is named twice in '" + list + "'");
    variants.push_back(std::move(v));
  }
  if (variants.empty()) throw Error("--mask: no variant in '" + list + "'");
  return variants;
}

void VariantResult::merge(const VariantResult& other) {
  inside.merge(other.inside);
  outside.merge(other.outside);
  if (other.scans_without_mask && missing_mask.empty()) missing_mask = other.missing_mask;
  scans_without_mask += other.scans_without_mask;
}

namespace {

// stem → file of a grid format; SemanticKITTI's four files count once, and
// the pipeline's *_vote.npz and *_masks.npz side files are not grids.
std::map<std::string, fs::path> grid_files(const fs::path& dir, const std::optional<OccupancyFormat>& format) {
  if (!fs::is_directory(dir)) throw DataError(dir, "folder does not exist");
  std::map<std::string, fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const fs::path& p = entry.path();
    const std::string stem = p.stem().string();
    // Side files of generate and of the studio's editing (NNNNNN.auto.npy is
    // the automatic grid a hand-edited NNNNNN.npy replaced).
    if (!entry.is_regular_file() || stem.ends_with("_vote") || stem.ends_with("_masks") || stem.ends_with("_provenance") || stem.ends_with(".auto"))
      continue;
    const auto guessed = guess_format(p);
    if (!guessed || *guessed == OccupancyFormat::Ply || *guessed == OccupancyFormat::Pcd) continue;
    // wildocc, nuscenes and wildocc-v1 share .npy; the format decides how to read it.
    if (format && format_extension(*guessed) != format_extension(*format) &&
        !(*format == OccupancyFormat::SemanticKitti && *guessed == OccupancyFormat::SemanticKitti))
      continue;
    if (*guessed == OccupancyFormat::SemanticKitti && p.extension() != ".label" && files.count(stem)) continue;
    files[stem] = p;
  }
  if (files.empty()) throw DataError(dir, "no occupancy grid files in the folder");
  return files;
}

}  // namespace

template <typename Map>
void keep_only(Map& files, const std::set<std::string>& stems) {
  for (auto it = files.begin(); it != files.end();) it = stems.count(it->first) ? std::next(it) : files.erase(it);
}

namespace {

// Frame stems ("000123") of the split's frames of one sequence.
std::set<std::string> stems_of(const std::set<uint32_t>& frames) {
  std::set<std::string> stems;
  for (uint32_t f : frames) stems.insert(layout::frame_name(f));
  return stems;
}

// The names a folder of one sequence's grids goes by: its own, and its
// parent's for SEQ/wildocc_truth/ (or any SEQ/FOLDER/).
std::vector<std::string> sequence_names_of(const fs::path& dir) {
  const fs::path absolute = fs::absolute(dir).lexically_normal();
  return {absolute.filename().string(), absolute.parent_path().filename().string()};
}

// The split frames for a pair of plain folders: those of the split's sequence
// named like the truth or the prediction folder (SEQ/, SEQ/wildocc_truth/).
// A split of one sequence used to be applied to any folder whatever its name.
std::set<std::string> split_stems_for_folders(const fs::path& list, const SplitFrames& split,
                                              const fs::path& truth_dir, const fs::path& pred_dir) {
  for (const fs::path& dir : {truth_dir, pred_dir})
    for (const std::string& name : sequence_names_of(dir))
      if (auto it = split.find(name); it != split.end()) return stems_of(it->second);
  std::string named;
  for (const auto& [name, frames] : split) named += (named.empty() ? "" : ", ") + name;
  throw DataError(list, "names sequence" + std::string(split.size() > 1 ? "s " : " ") + named + "; neither " +
                            truth_dir.string() + " nor " + pred_dir.string() +
                            " is named after one (SEQ/ or SEQ/wildocc_truth/): evaluate the dataset folders instead");
}

// "000004, 000007 and 3 more".
std::string some_stems(const std::vector<std::string>& stems) {
  std::string text;
  for (size_t n = 0; n < std::min<size_t>(stems.size(), 5); ++n) text += (n ? ", " : "") + stems[n];
  if (stems.size() > 5) text += " and " + std::to_string(stems.size() - 5) + " more";
  return text;
}

// The split's frames without a truth grid or a prediction: refused, or (allow_missing) left out and counted.
template <typename Files>
size_t check_split_frames(const std::set<std::string>& stems, Files& truths, Files& preds, const fs::path& truth_dir,
                          const fs::path& pred_dir, const EvalOptions& o) {
  std::vector<std::string> no_truth, no_prediction;
  for (const std::string& stem : stems) {
    if (!truths.count(stem)) no_truth.push_back(stem);
    else if (!preds.count(stem)) no_prediction.push_back(stem);
  }
  if (!o.allow_missing && !no_truth.empty())
    throw DataError(o.split, std::to_string(no_truth.size()) + " of its " + std::to_string(stems.size()) +
                                 " frames have no truth grid in " + truth_dir.string() + ": " + some_stems(no_truth) +
                                 " (--allow-missing scores the others)");
  if (!o.allow_missing && !no_prediction.empty())
    throw DataError(o.split, std::to_string(no_prediction.size()) + " of its " + std::to_string(stems.size()) +
                                 " frames have no prediction in " + pred_dir.string() + ": " +
                                 some_stems(no_prediction) + " (--allow-missing scores the others)");
  for (const auto& stem : no_truth) preds.erase(stem);
  for (const auto& stem : no_prediction) truths.erase(stem);
  return no_truth.size() + no_prediction.size();
}

// EvalOptions::grid's rule for one pair of folders.
GridSpec pair_grid(const fs::path& truth_dir, const fs::path& pred_dir, const EvalOptions& o) {
  if (o.grid) {
    // The files lie on the grids their grid.yaml files record: a --grid naming another is refused (issue 35).
    check_requested_grid(truth_dir, o.truth_format, *o.grid);
    check_requested_grid(pred_dir, o.prediction_format, *o.grid);
    return *o.grid;
  }
  const auto truth = recorded_grid(truth_dir, o.truth_format), pred = recorded_grid(pred_dir, o.prediction_format);
  if (truth && pred && !truth->same_geometry(*pred))
    throw DataError(pred_dir / kLabelsFolderFile, "records the grid " + pred->describe() + ", the truth's " +
                                                      (truth_dir / kLabelsFolderFile).string() + " " + truth->describe() +
                                                      ": the two cannot be scored voxel by voxel (convert one onto the other's grid: convert --to-grid)");
  return truth ? *truth : pred ? *pred : GridSpec::paper_default();
}

// 1 where `mask` is 0.
std::vector<uint8_t> inverted(const std::vector<uint8_t>& mask) {
  std::vector<uint8_t> out(mask.size());
  for (size_t v = 0; v < mask.size(); ++v) out[v] = mask[v] ? 0 : 1;
  return out;
}

// One scan scored for one variant into `into`: inside the product of its
// masks and outside it; a mask the scan lacks makes it absent, scored nowhere.
void score_variant(const OccupancyGrid& truth, const OccupancyGrid& pred, VariantResult& into) {
  const EvalVariant& v = into.variant;
  if (v.masks.empty()) {
    into.inside.add(truth, pred);
    return;
  }
  std::vector<uint8_t> inside(truth.size(), 1);
  for (const std::string& name : v.masks) {
    const std::vector<uint8_t>* mask = truth.mask(name);
    if (!mask) {
      if (into.missing_mask.empty()) into.missing_mask = name;
      ++into.scans_without_mask;
      return;
    }
    for (size_t n = 0; n < inside.size(); ++n) inside[n] &= (*mask)[n] ? 1 : 0;
  }
  into.inside.add(truth, pred, &inside);
  const std::vector<uint8_t> outside = inverted(inside);
  into.outside.add(truth, pred, &outside);
}

// The sequence whose poses place RayIoU's origins: --seq, else the folder
// holding the truth (SEQ/wildocc_truth/), else the "sequence" that
// generate's manifest.json (in the truth's folder or the prediction's)
// names, as given or from beside that folder; none when neither opens.
std::optional<Sequence> rayiou_sequence(const fs::path& truth_dir, const fs::path& pred_dir, const EvalOptions& o) {
  if (o.sequence) return Sequence::open(*o.sequence);
  std::vector<fs::path> candidates{fs::absolute(truth_dir).lexically_normal().parent_path()};
  for (const fs::path& dir : {truth_dir, pred_dir}) {
    std::ifstream in(dir / "manifest.json");
    if (!in) continue;
    try {
      const auto manifest = nlohmann::json::parse(in);
      if (!manifest.contains("sequence") || !manifest["sequence"].is_string()) continue;
      const fs::path named = manifest["sequence"].get<std::string>();
      candidates.push_back(named);
      candidates.push_back(fs::absolute(dir).parent_path() / named);
    } catch (const nlohmann::json::exception&) {
    }
  }
  for (const fs::path& dir : candidates)
    if (fs::exists(dir / "poses.txt")) {
      try {
        return Sequence::open(dir);
      } catch (const Error&) {
      }
    }
  return std::nullopt;
}

// The frame a stem names ("000123"), placed in the sequence.
std::vector<Eigen::Vector3d> rayiou_origins_for(const std::optional<Sequence>& seq, const std::string& stem, const GridSpec& grid) {
  if (!seq) return {own_sensor_origin(grid)};
  uint32_t frame = 0;
  try {
    frame = static_cast<uint32_t>(std::stoul(stem));
  } catch (const std::exception&) {
    throw DataError(seq->root(), "RayIoU: the grid " + stem + " names no frame number");
  }
  const std::optional<size_t> index = seq->index_of_frame(frame);
  if (!index) throw DataError(seq->root(), "RayIoU: frame " + stem + " is not a scan of this sequence (--seq names another?)");
  return rayiou_origins(*seq, *index, grid);
}

// A scan's row of --per-scan.
void fill_row(ScanRow& row, const std::vector<VariantResult>& variants, const ConfusionMatrix& single, const RayIouCounts& rays,
              bool rayiou, const OccupancyGrid& truth, const OccupancyGrid& pred, const std::vector<uint8_t>& evaluated) {
  const auto figures = [&](const ConfusionMatrix& m) { return ScanRow::Figures{m.geometry_iou(), m.miou(evaluated), m.total()}; };
  if (variants.empty()) row.variants.push_back(figures(single));
  for (const VariantResult& v : variants)
    row.variants.push_back(v.absent() ? ScanRow::Figures{std::nan(""), std::nan(""), 0} : figures(v.inside));
  row.rayiou = rayiou ? rays.rayiou(evaluated) : std::nan("");
  row.truth_occupied = truth.occupied_count();
  row.predicted_occupied = pred.occupied_count();
}

// A folder's (or a list's) scans scored pair by pair, from several threads,
// each into sums of its own (integers: the totals are the same whatever
// order scans come in). A scan's own sums are kept apart only for its
// --per-scan row. A bad pair still stops the run with its own message.
class PairScorer {
 public:
  PairScorer(const EvalOptions& o, const GridSpec& grid, const Ontology& ontology)
      : o_(o), grid_(grid), several_(!o.variants.empty()), evaluated_(ontology.evaluated_ids()),
        thread_sums_([this] { return fresh(); }) {}

  // The truth masks the scoring reads (none other need decompressing).
  std::set<std::string> truth_masks() const {
    std::set<std::string> names;
    for (const EvalVariant& v : o_.variants) names.insert(v.masks.begin(), v.masks.end());
    if (!o_.mask.empty()) names.insert(o_.mask);
    if (o_.causes) names.insert(kObservedMask);
    return names;
  }

  // One pair; `row` (when set) takes the scan's own figures.
  void add(const std::string& stem, const fs::path& truth_file, const OccupancyGrid& truth, const OccupancyGrid& pred,
           const std::vector<Eigen::Vector3d>& origins, const std::vector<Eigen::Vector3f>& directions, ScanRow* row) {
    Sums& sums = thread_sums_.local();
    if (!row) return score(truth_file, truth, pred, origins, directions, sums);
    Sums scan = fresh();
    score(truth_file, truth, pred, origins, directions, scan);
    row->stem = stem;
    fill_row(*row, scan.variants, scan.matrix, scan.rays, o_.rayiou, truth, pred, evaluated_);
    merge(sums, scan);
  }

  void total_into(EvalResult& result) {
    Sums total = fresh();
    for (const Sums& sums : thread_sums_) merge(total, sums);
    result.matrix = several_ ? total.variants.front().inside : total.matrix;
    result.outside = total.outside;
    result.variants = std::move(total.variants);
    if (o_.causes) result.causes = total.causes;
    result.rays = total.rays;
    result.voxels = total.voxels;
    result.has_outside = !several_ && !o_.mask.empty();
  }

 private:
  struct Sums {
    ConfusionMatrix matrix, outside;
    ErrorCauseTable causes;
    std::vector<VariantResult> variants;
    RayIouCounts rays;
    uint64_t voxels = 0;
  };
  Sums fresh() const {
    Sums sums;
    for (const EvalVariant& v : o_.variants) sums.variants.push_back({v, {}, {}, 0, {}});
    return sums;
  }
  void score(const fs::path& truth_file, const OccupancyGrid& truth, const OccupancyGrid& pred,
             const std::vector<Eigen::Vector3d>& origins, const std::vector<Eigen::Vector3f>& directions, Sums& into) const {
    const uint64_t before = (several_ ? into.variants.front().inside : into.matrix).total();
    if (several_) {
      for (VariantResult& v : into.variants) score_variant(truth, pred, v);
    } else {
      const std::vector<uint8_t>* mask = nullptr;
      if (!o_.mask.empty() && !(mask = truth.mask(o_.mask))) throw DataError(truth_file, "has no mask '" + o_.mask + "'");
      if (o_.causes) {
        const std::vector<uint8_t>* observed = truth.mask(kObservedMask);
        if (!observed)
          throw DataError(truth_file, std::string("has no ") + kObservedMask +
                                          ": --causes needs the synthetic world's truth (SEQ/wildocc_truth/)");
        into.causes.add(truth, pred, *observed, mask);
      }
      into.matrix.add(truth, pred, mask);
      if (mask) {
        const std::vector<uint8_t> outside = inverted(*mask);
        into.outside.add(truth, pred, &outside);
      }
    }
    if (o_.rayiou) into.rays.add(truth, pred, grid_, origins, directions);
    into.voxels += (several_ ? into.variants.front().inside : into.matrix).total() - before;
  }
  static void merge(Sums& into, const Sums& from) {
    into.matrix.merge(from.matrix);
    into.outside.merge(from.outside);
    for (size_t v = 0; v < from.variants.size(); ++v) into.variants[v].merge(from.variants[v]);
    into.causes.merge(from.causes);
    into.rays.merge(from.rays);
    into.voxels += from.voxels;
  }

  const EvalOptions& o_;
  const GridSpec& grid_;
  const bool several_;
  const std::vector<uint8_t> evaluated_;
  tbb::enumerable_thread_specific<Sums> thread_sums_;
};

EvalResult evaluate_pair(const fs::path& truth_dir, const fs::path& pred_dir, const EvalOptions& o,
                         const std::optional<std::set<std::string>>& stems, const Ontology& ontology, Progress& progress) {
  if (o.mask == "invalid")  // a mask selects what is scored; the invalid voxels already read as ignore
    throw Error("--mask invalid would score only SemanticKITTI's invalid voxels, which are ignored; "
                "a mask names what to score (mask_lidar, mask_camera, occluded)");
  const auto truth_format = folder_format(truth_dir, o.truth_format);
  const auto pred_format = folder_format(pred_dir, o.prediction_format);
  const GridSpec grid = pair_grid(truth_dir, pred_dir, o);
  auto truths = grid_files(truth_dir, truth_format);
  auto preds = grid_files(pred_dir, pred_format);
  size_t missing = 0;
  if (stems) {
    keep_only(truths, *stems);
    keep_only(preds, *stems);
    if (preds.empty() && truths.empty()) throw DataError(o.split, "no grid of the split in " + pred_dir.string());
    missing = check_split_frames(*stems, truths, preds, truth_dir, pred_dir, o);
  }
  for (const auto& [stem, file] : preds)
    if (!truths.count(stem)) throw DataError(file, "no truth grid with stem " + stem + " in " + truth_dir.string());
  for (const auto& [stem, file] : truths)
    if (!preds.count(stem)) throw DataError(file, "no prediction with stem " + stem + " in " + pred_dir.string());
  EvalResult result;
  result.split_frames_missing = missing;
  // RayIoU's query rays and where they start (ray_iou.h).
  std::optional<Sequence> sequence;
  std::vector<Eigen::Vector3f> directions;
  if (o.rayiou) {
    directions = rayiou_directions();
    sequence = rayiou_sequence(truth_dir, pred_dir, o);
    result.has_rayiou = true;
    result.rayiou_origins = sequence ? "the scan's and its neighbours' LiDAR origins (" + sequence->root().string() + ")"
                                     : "the scan's own LiDAR origin only (no sequence found beside the truth: --seq SEQ adds its neighbours')";
  }
  progress.begin("eval " + pred_dir.filename().string(), preds.size());
  PairScorer scorer(o, grid, ontology);
  // Only the masks scored are read (a compressed mask costs about as much as
  // the labels); a prediction's, never.
  OccupancyIoOptions truth_reading, prediction_reading;
  truth_reading.masks = scorer.truth_masks();
  prediction_reading.masks.emplace();
  std::vector<std::pair<std::string, fs::path>> pairs(preds.begin(), preds.end());
  if (o.per_scan) result.rows.resize(pairs.size());
  constexpr size_t kBatch = 32;
  for (size_t begin = 0; begin < pairs.size(); begin += kBatch) {
    progress.check_cancelled();
    const size_t end = std::min(pairs.size(), begin + kBatch);
    tbb::parallel_for(begin, end, [&](size_t n) {
      const auto& [stem, pred_file] = pairs[n];
      const fs::path& truth_file = truths.at(stem);
      const OccupancyGrid truth =
          read_occupancy(truth_file, truth_format.value_or(*guess_format(truth_file)), grid, ontology, truth_reading);
      const OccupancyGrid pred =
          read_occupancy(pred_file, pred_format.value_or(*guess_format(pred_file)), grid, ontology, prediction_reading);
      scorer.add(stem, truth_file, truth, pred,
                 o.rayiou ? rayiou_origins_for(sequence, stem, grid) : std::vector<Eigen::Vector3d>{}, directions,
                 o.per_scan ? &result.rows[n] : nullptr);
    });
    result.scans += end - begin;
    progress.advance(result.scans);
  }
  scorer.total_into(result);
  progress.end();
  return result;
}

bool holds_grids(const fs::path& dir) {
  if (!fs::is_directory(dir)) return false;
  try {
    grid_files(dir, folder_format(dir, std::nullopt));
    return true;
  } catch (const DataError&) {
    return false;
  }
}

}  // namespace

std::map<std::string, fs::path> sequence_grid_folders(const fs::path& dir) {
  if (!fs::is_directory(dir)) throw DataError(dir, "folder does not exist");
  if (holds_grids(dir)) return {{"", dir}};
  std::map<std::string, fs::path> folders;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (!entry.is_directory()) continue;
    const std::string name = entry.path().filename().string();
    if (holds_grids(entry.path())) folders[name] = entry.path();
    else if (holds_grids(entry.path() / synth::kTruthDir)) folders[name] = entry.path() / synth::kTruthDir;
  }
  if (folders.empty())
    throw DataError(dir, std::string("no occupancy grid files in the folder, nor in sequence sub-folders (<seq>/ or <seq>/") +
                             synth::kTruthDir + "/)");
  return folders;
}

EvalResult evaluate_folders(const fs::path& truth_dir, const fs::path& pred_dir, const EvalOptions& o,
                            const Ontology& ontology, Progress& progress) {
  std::optional<std::set<std::string>> stems;
  if (!o.split.empty()) stems = split_stems_for_folders(o.split, read_split_list(o.split), truth_dir, pred_dir);
  return evaluate_pair(truth_dir, pred_dir, o, stems, ontology, progress);
}

EvalResult evaluate_grids(const std::vector<OccupancyGrid>& truth, const std::vector<OccupancyGrid>& pred,
                          const EvalOptions& o, const GridSpec& grid, const Ontology& ontology) {
  if (truth.size() != pred.size())
    throw Error("eval: " + std::to_string(truth.size()) + " truth grids but " + std::to_string(pred.size()) + " predictions");
  if (o.causes) throw Error("eval: the error causes need the truth's folder (its mask_observed): score folders");
  for (size_t n = 0; n < truth.size(); ++n)
    if (truth[n].dims() != grid.dims || pred[n].dims() != grid.dims)
      throw Error("eval: grid " + std::to_string(n) + " is not of the grid's shape " + grid.describe());
  EvalResult result;
  std::vector<Eigen::Vector3f> directions;
  if (o.rayiou) {
    directions = rayiou_directions();
    result.has_rayiou = true;
    result.rayiou_origins = "the scan's own LiDAR origin only (grids given as arrays carry no poses)";
  }
  PairScorer scorer(o, grid, ontology);
  if (o.per_scan) result.rows.resize(truth.size());
  const std::vector<Eigen::Vector3d> origins{own_sensor_origin(grid)};
  tbb::parallel_for(size_t{0}, truth.size(), [&](size_t n) {
    scorer.add(std::to_string(n), "grid " + std::to_string(n), truth[n], pred[n], origins, directions,
               o.per_scan ? &result.rows[n] : nullptr);
  });
  result.scans = truth.size();
  scorer.total_into(result);
  return result;
}

namespace {
// The variants, outside sums, rays and rows of one sequence's result into the dataset's.
void merge_extras(EvalResult& overall, const EvalResult& r, const std::string& sequence) {
  overall.outside.merge(r.outside);
  overall.has_outside = r.has_outside;
  if (overall.variants.empty())
    for (const VariantResult& v : r.variants) overall.variants.push_back({v.variant, {}, {}, 0, {}});
  for (size_t v = 0; v < r.variants.size(); ++v) overall.variants[v].merge(r.variants[v]);
  overall.rays.merge(r.rays);
  overall.has_rayiou = r.has_rayiou;
  if (overall.rayiou_origins.empty()) overall.rayiou_origins = r.rayiou_origins;
  for (ScanRow row : r.rows) {
    row.sequence = sequence;
    overall.rows.push_back(std::move(row));
  }
}
}  // namespace

DatasetEvalResult evaluate_dataset(const fs::path& truth_dir, const fs::path& pred_dir, const EvalOptions& o,
                                   const Ontology& ontology, Progress& progress) {
  const auto truths = sequence_grid_folders(truth_dir);
  const auto preds = sequence_grid_folders(pred_dir);
  DatasetEvalResult result;
  const bool plain_truth = truths.count(""), plain_pred = preds.count("");
  if (plain_truth && plain_pred) {
    result.overall = evaluate_folders(truths.at(""), preds.at(""), o, ontology, progress);
    result.sequences.emplace_back("", result.overall);
    return result;
  }
  if (plain_truth != plain_pred)
    throw DataError(plain_truth ? pred_dir : truth_dir,
                    "holds one folder per sequence while " + (plain_truth ? truth_dir : pred_dir).string() +
                        " holds grids itself: name the matching sequence folder");
  std::optional<SplitFrames> split;
  if (!o.split.empty()) split = read_split_list(o.split);
  if (split)  // a sequence of the split that neither folder holds is not scored by leaving it out
    for (const auto& [name, frames] : *split) {
      if (truths.count(name) && preds.count(name)) continue;
      if (!o.allow_missing)
        throw DataError(o.split, "names sequence " + name + " (" + std::to_string(frames.size()) +
                                     " frames), which " + (truths.count(name) ? pred_dir : truth_dir).string() +
                                     " does not hold (--allow-missing scores the others)");
      result.overall.split_frames_missing += frames.size();
    }
  for (const auto& [name, folder] : preds) {
    if (split && !split->count(name)) continue;
    if (!truths.count(name) && !(split && o.allow_missing))
      throw DataError(folder, "no truth for sequence " + name + " in " + truth_dir.string());
  }
  for (const auto& [name, folder] : truths) {
    if (split && !split->count(name)) continue;
    if (!preds.count(name)) {
      if (split && o.allow_missing) continue;  // counted above
      throw DataError(folder, "no prediction for sequence " + name + " in " + pred_dir.string());
    }
    std::optional<std::set<std::string>> stems;
    if (split) stems = stems_of(split->at(name));
    EvalResult r = evaluate_pair(folder, preds.at(name), o, stems, ontology, progress);
    merge_extras(result.overall, r, name);
    result.overall.matrix.merge(r.matrix);
    result.overall.causes.merge(r.causes);
    result.overall.scans += r.scans;
    result.overall.voxels += r.voxels;
    result.overall.split_frames_missing += r.split_frames_missing;
    result.sequences.emplace_back(name, std::move(r));
  }
  if (result.sequences.empty()) throw DataError(o.split, "names no sequence of " + pred_dir.string());
  return result;
}

}  // namespace wildocc
