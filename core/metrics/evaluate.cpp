#include "core/metrics/evaluate.h"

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
#include <fstream>
#include <set>

namespace wildocc {
namespace fs = std::filesystem;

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

std::string percent(double v) {
  if (std::isnan(v)) return "   -  ";
  char buf[16];
  std::snprintf(buf, sizeof buf, "%6.2f", 100 * v);
  return buf;
}

// The mIoU is a NaN-mean (confusion.h): when an evaluated class is in neither
// the truth nor the prediction it leaves the mean, and this says so.
std::string miou_classes_note(const ConfusionMatrix& m, const Ontology& ontology) {
  const std::vector<uint8_t> evaluated = ontology.evaluated_ids();
  const size_t present = m.miou_class_count(evaluated);
  if (present == evaluated.size()) return "";
  return "  (over " + std::to_string(present) + " of the " + std::to_string(evaluated.size()) + " evaluated classes)";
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
  progress.begin("eval " + pred_dir.filename().string(), preds.size());
  // Scans are read and counted a few at a time (reading dominates: 80 scans
  // took 0.24 s on one core against numpy's 0.55 s); the per-scan sums are
  // integers, merged in stem order, so the totals are the same whatever runs
  // first. A bad file still stops the run with its own message.
  struct ScanSums {
    ConfusionMatrix matrix;
    ErrorCauseTable causes;
  };
  std::vector<std::pair<std::string, fs::path>> pairs(preds.begin(), preds.end());
  constexpr size_t kBatch = 32;
  for (size_t begin = 0; begin < pairs.size(); begin += kBatch) {
    progress.check_cancelled();
    const size_t end = std::min(pairs.size(), begin + kBatch);
    std::vector<ScanSums> sums(end - begin);
    tbb::parallel_for(begin, end, [&](size_t n) {
      const auto& [stem, pred_file] = pairs[n];
      const fs::path& truth_file = truths.at(stem);
      const OccupancyGrid truth = read_occupancy(truth_file, truth_format.value_or(*guess_format(truth_file)), grid, ontology);
      const OccupancyGrid pred = read_occupancy(pred_file, pred_format.value_or(*guess_format(pred_file)), grid, ontology);
      const std::vector<uint8_t>* mask = nullptr;
      if (!o.mask.empty() && !(mask = truth.mask(o.mask))) throw DataError(truth_file, "has no mask '" + o.mask + "'");
      ScanSums& scan = sums[n - begin];
      if (o.causes) {
        const std::vector<uint8_t>* observed = truth.mask(kObservedMask);
        if (!observed)
          throw DataError(truth_file, std::string("has no ") + kObservedMask +
                                          ": --causes needs the synthetic world's truth (SEQ/wildocc_truth/)");
        scan.causes.add(truth, pred, *observed, mask);
      }
      scan.matrix.add(truth, pred, mask);
    });
    for (const ScanSums& scan : sums) {
      result.matrix.merge(scan.matrix);
      if (o.causes) result.causes.merge(scan.causes);
      result.voxels += scan.matrix.total();
      progress.advance(++result.scans);
    }
  }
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

std::string format_eval_table(const EvalResult& r, const Ontology& ontology) {
  std::ostringstream out;
  out << r.scans << " scans, " << r.voxels << " voxels scored\n";
  if (r.split_frames_missing > 0)
    out << r.split_frames_missing << " frames of the split left out (no truth or no prediction; --allow-missing)\n";
  out << "geometry IoU  " << percent(r.matrix.geometry_iou()) << "\n";
  out << "mIoU          " << percent(r.matrix.miou(ontology.evaluated_ids())) << miou_classes_note(r.matrix, ontology)
      << "\n\n";
  out << "class      IoU %    truth voxels    predicted\n";
  for (const auto& cls : ontology.occupancy_classes()) {
    if (cls.id == kEmpty || cls.id == kIgnore) continue;
    uint64_t row = 0, col = 0;
    for (int o = 0; o < 256; ++o) {
      row += r.matrix.at(cls.id, static_cast<uint8_t>(o));
      col += r.matrix.at(static_cast<uint8_t>(o), cls.id);
    }
    char line[128];
    std::snprintf(line, sizeof line, "%-9s %s %15llu %12llu%s\n", cls.name.c_str(), percent(r.matrix.class_iou(cls.id)).c_str(),
                  static_cast<unsigned long long>(row), static_cast<unsigned long long>(col), cls.evaluated ? "" : "  (not in mIoU)");
    out << line;
  }
  return out.str();
}

std::string eval_json(const EvalResult& r, const Ontology& ontology) {
  auto number = [](double v) { return std::isnan(v) ? nlohmann::json(nullptr) : nlohmann::json(v); };
  nlohmann::json classes = nlohmann::json::object();
  for (const auto& cls : ontology.occupancy_classes())
    if (cls.id != kEmpty && cls.id != kIgnore) classes[cls.name] = number(r.matrix.class_iou(cls.id));
  nlohmann::json matrix = nlohmann::json::array();
  std::vector<uint8_t> ids;
  for (const auto& cls : ontology.occupancy_classes())
    if (cls.id != kIgnore) ids.push_back(cls.id);
  for (uint8_t t : ids) {
    nlohmann::json row = nlohmann::json::array();
    for (uint8_t p : ids) row.push_back(r.matrix.at(t, p));
    matrix.push_back(row);
  }
  return nlohmann::json{{"scans", r.scans}, {"voxels", r.voxels}, {"geometry_iou", number(r.matrix.geometry_iou())},
                        {"miou", number(r.matrix.miou(ontology.evaluated_ids()))},
                        {"miou_classes", r.matrix.miou_class_count(ontology.evaluated_ids())}, {"class_iou", classes},
                        {"confusion_ids", ids}, {"confusion", matrix}}
      .dump(2);
}

std::string eval_csv(const EvalResult& r, const Ontology& ontology) {
  std::ostringstream out;
  out << "metric,value\ngeometry_iou," << r.matrix.geometry_iou() << "\nmiou," << r.matrix.miou(ontology.evaluated_ids()) << "\n";
  for (const auto& cls : ontology.occupancy_classes())
    if (cls.id != kEmpty && cls.id != kIgnore) out << "iou_" << cls.name << "," << r.matrix.class_iou(cls.id) << "\n";
  return out.str();
}

}  // namespace wildocc

namespace wildocc {

std::string format_dataset_eval_table(const DatasetEvalResult& r, const Ontology& ontology) {
  const std::string causes = r.overall.causes.empty() ? "" : format_error_cause_table(r.overall.causes, ontology);
  if (!r.per_sequence()) return format_eval_table(r.overall, ontology) + causes;
  std::ostringstream out;
  out << "sequence   scans        voxels  geometry IoU    mIoU\n";
  for (const auto& [name, s] : r.sequences) {
    char line[160];
    std::snprintf(line, sizeof line, "%-9s %6zu %13llu  %s        %s", name.c_str(), s.scans,
                  static_cast<unsigned long long>(s.voxels), percent(s.matrix.geometry_iou()).c_str(),
                  percent(s.matrix.miou(ontology.evaluated_ids())).c_str());
    out << line << miou_classes_note(s.matrix, ontology) << '\n';
  }
  out << "\noverall: " << format_eval_table(r.overall, ontology) << causes;
  return out.str();
}

std::string dataset_eval_json(const DatasetEvalResult& r, const Ontology& ontology) {
  nlohmann::json json = nlohmann::json::parse(eval_json(r.overall, ontology));
  if (!r.overall.causes.empty()) json["causes"] = nlohmann::json::parse(error_cause_json(r.overall.causes, ontology));
  if (r.per_sequence()) {
    nlohmann::json sequences = nlohmann::json::object();
    for (const auto& [name, s] : r.sequences) sequences[name] = nlohmann::json::parse(eval_json(s, ontology));
    json["sequences"] = sequences;
  }
  return json.dump(2);
}

}  // namespace wildocc
