#include "core/metrics/evaluate.h"

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/common/error.h"
#include "core/common/progress.h"
#include "core/ontology/ontology.h"
#include "core/rellis/sequence_writer.h"
#include <fstream>
#include <set>

namespace wildocc {
namespace fs = std::filesystem;

namespace {

// stem → file of a grid format; SemanticKITTI's four files count once, and
// the pipeline's *_vote.npz side files are not grids.
std::map<std::string, fs::path> grid_files(const fs::path& dir, const std::optional<OccupancyFormat>& format) {
  if (!fs::is_directory(dir)) throw DataError(dir, "folder does not exist");
  std::map<std::string, fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const fs::path& p = entry.path();
    const std::string stem = p.stem().string();
    // Side files of generate and of the studio's editing (NNNNNN.auto.npy is
    // the automatic grid a hand-edited NNNNNN.npy replaced).
    if (!entry.is_regular_file() || stem.ends_with("_vote") || stem.ends_with("_provenance") || stem.ends_with(".auto"))
      continue;
    const auto guessed = guess_format(p);
    if (!guessed || *guessed == OccupancyFormat::Ply || *guessed == OccupancyFormat::Pcd) continue;
    if (format && *guessed != *format && !(*format == OccupancyFormat::NuScenes && *guessed == OccupancyFormat::WildOcc))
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

}  // namespace

// Frame stems of a split list.
static std::set<std::string> split_stems(const fs::path& list) {
  if (!fs::exists(list)) throw DataError(list, "split list does not exist");
  std::ifstream in(list);
  std::set<std::string> stems;
  std::string scan, label;
  while (in >> scan >> label) stems.insert(fs::path(scan).stem().string());
  if (stems.empty()) throw DataError(list, "split list names no scans");
  return stems;
}

template <typename Map>
void keep_only(Map& files, const std::set<std::string>& stems) {
  for (auto it = files.begin(); it != files.end();) it = stems.count(it->first) ? std::next(it) : files.erase(it);
}

EvalResult evaluate_folders(const fs::path& truth_dir, const fs::path& pred_dir, const EvalOptions& o,
                            const Ontology& ontology, Progress& progress) {
  auto truths = grid_files(truth_dir, o.truth_format);
  auto preds = grid_files(pred_dir, o.prediction_format);
  if (!o.split.empty()) {
    const auto stems = split_stems(o.split);
    keep_only(truths, stems);
    keep_only(preds, stems);
    if (preds.empty() && truths.empty()) throw DataError(o.split, "no grid of the split in " + pred_dir.string());
  }
  for (const auto& [stem, file] : preds)
    if (!truths.count(stem)) throw DataError(file, "no truth grid with stem " + stem + " in " + truth_dir.string());
  for (const auto& [stem, file] : truths)
    if (!preds.count(stem)) throw DataError(file, "no prediction with stem " + stem + " in " + pred_dir.string());
  EvalResult result;
  progress.begin("eval", preds.size());
  for (const auto& [stem, pred_file] : preds) {
    progress.check_cancelled();
    const fs::path& truth_file = truths.at(stem);
    const OccupancyGrid truth = read_occupancy(truth_file, o.truth_format.value_or(*guess_format(truth_file)), o.grid, ontology);
    const OccupancyGrid pred = read_occupancy(pred_file, o.prediction_format.value_or(*guess_format(pred_file)), o.grid, ontology);
    const std::vector<uint8_t>* mask = nullptr;
    if (!o.mask.empty() && !(mask = truth.mask(o.mask))) throw DataError(truth_file, "has no mask '" + o.mask + "'");
    const uint64_t before = result.matrix.total();
    result.matrix.add(truth, pred, mask);
    result.voxels += result.matrix.total() - before;
    progress.advance(++result.scans);
  }
  progress.end();
  return result;
}

std::string format_eval_table(const EvalResult& r, const Ontology& ontology) {
  std::ostringstream out;
  out << r.scans << " scans, " << r.voxels << " voxels scored\n";
  out << "geometry IoU  " << percent(r.matrix.geometry_iou()) << "\n";
  out << "mIoU          " << percent(r.matrix.miou(ontology.evaluated_ids())) << "\n\n";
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
                        {"miou", number(r.matrix.miou(ontology.evaluated_ids()))}, {"class_iou", classes},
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
