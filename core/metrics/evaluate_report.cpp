// The tables, JSON and CSV of `wildocc eval` (evaluate.h): what the
// scoring in evaluate.cpp summed, put into words and files.
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/metrics/evaluate.h"
#include "core/ontology/ontology.h"

namespace wildocc {

namespace {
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

namespace {
// Geometry IoU, mIoU and the per-class table of one confusion matrix.
std::string matrix_table(const ConfusionMatrix& m, const Ontology& ontology) {
  std::ostringstream out;
  out << "geometry IoU  " << percent(m.geometry_iou()) << "\n";
  out << "mIoU          " << percent(m.miou(ontology.evaluated_ids())) << miou_classes_note(m, ontology) << "\n\n";
  out << "class      IoU %    truth voxels    predicted\n";
  for (const auto& cls : ontology.occupancy_classes()) {
    if (cls.id == kEmpty || cls.id == kIgnore) continue;
    uint64_t row = 0, col = 0;
    for (int o = 0; o < 256; ++o) {
      row += m.at(cls.id, static_cast<uint8_t>(o));
      col += m.at(static_cast<uint8_t>(o), cls.id);
    }
    char line[128];
    std::snprintf(line, sizeof line, "%-9s %s %15llu %12llu%s\n", cls.name.c_str(), percent(m.class_iou(cls.id)).c_str(),
                  static_cast<unsigned long long>(row), static_cast<unsigned long long>(col), cls.evaluated ? "" : "  (not in mIoU)");
    out << line;
  }
  return out.str();
}

std::string outside_line(const ConfusionMatrix& m, const Ontology& ontology) {
  return "outside the mask (unobserved): geometry IoU " + percent(m.geometry_iou()) + ", mIoU " +
         percent(m.miou(ontology.evaluated_ids())) + ", " + std::to_string(m.total()) + " voxels\n";
}

std::string variant_title(const VariantResult& v) {
  std::string masks;
  for (const std::string& m : v.variant.masks) masks += (masks.empty() ? "" : " and ") + m;
  return "variant " + v.variant.key + (masks.empty() ? " (every voxel)" : " (inside " + masks + ")");
}

std::string rayiou_table(const RayIouCounts& rays, const std::string& origins, const Ontology& ontology) {
  std::ostringstream out;
  const std::vector<uint8_t> evaluated = ontology.evaluated_ids();
  out << "RayIoU        " << percent(rays.rayiou(evaluated)) << "   (" << rays.rays() << " rays the truth stops; from " << origins << ")\n";
  out << "class     RayIoU@1 RayIoU@2 RayIoU@4   truth rays\n";
  for (const auto& cls : ontology.occupancy_classes()) {
    if (!cls.evaluated || cls.id == kEmpty || cls.id == kIgnore) continue;
    char line[128];
    std::snprintf(line, sizeof line, "%-9s   %s   %s   %s %12llu\n", cls.name.c_str(), percent(rays.class_iou(0, cls.id)).c_str(),
                  percent(rays.class_iou(1, cls.id)).c_str(), percent(rays.class_iou(2, cls.id)).c_str(),
                  static_cast<unsigned long long>(rays.truth_rays(cls.id)));
    out << line;
  }
  char line[128];
  std::snprintf(line, sizeof line, "mean        %s   %s   %s\n", percent(rays.rayiou(0, evaluated)).c_str(),
                percent(rays.rayiou(1, evaluated)).c_str(), percent(rays.rayiou(2, evaluated)).c_str());
  out << line;
  return out.str();
}
}  // namespace

std::string format_eval_table(const EvalResult& r, const Ontology& ontology) {
  std::ostringstream out;
  out << r.scans << " scans, " << r.voxels << " voxels scored\n";
  if (r.split_frames_missing > 0)
    out << r.split_frames_missing << " frames of the split left out (no truth or no prediction; --allow-missing)\n";
  if (r.variants.empty()) {
    out << matrix_table(r.matrix, ontology);
    if (r.has_outside) out << "\n" << outside_line(r.outside, ontology);
  }
  for (const VariantResult& v : r.variants) {
    out << "\n== " << variant_title(v) << " ==\n";
    if (v.absent()) {
      out << "absent: " << v.scans_without_mask << " of the " << r.scans << " truth scans have no " << v.missing_mask << "\n";
      continue;
    }
    out << v.inside.total() << " voxels scored\n" << matrix_table(v.inside, ontology);
    if (!v.variant.masks.empty()) out << outside_line(v.outside, ontology);
  }
  if (r.has_rayiou) out << "\n" << rayiou_table(r.rays, r.rayiou_origins, ontology);
  return out.str();
}

namespace {
nlohmann::json number_or_null(double v) { return std::isnan(v) ? nlohmann::json(nullptr) : nlohmann::json(v); }

// {"iou", "miou", "per_class", "voxels"}: fractions in [0, 1], as the rest of the JSON.
nlohmann::json matrix_json(const ConfusionMatrix& m, const Ontology& ontology) {
  nlohmann::json classes = nlohmann::json::object();
  for (const auto& cls : ontology.occupancy_classes())
    if (cls.id != kEmpty && cls.id != kIgnore) classes[cls.name] = number_or_null(m.class_iou(cls.id));
  return {{"iou", number_or_null(m.geometry_iou())}, {"miou", number_or_null(m.miou(ontology.evaluated_ids()))},
          {"per_class", classes}, {"voxels", m.total()}};
}

nlohmann::json rayiou_json(const RayIouCounts& rays, const std::string& origins, const Ontology& ontology) {
  const std::vector<uint8_t> evaluated = ontology.evaluated_ids();
  nlohmann::json classes = nlohmann::json::object();
  for (const auto& cls : ontology.occupancy_classes())
    if (cls.evaluated && cls.id != kEmpty && cls.id != kIgnore)
      classes[cls.name] = {{"1m", number_or_null(rays.class_iou(0, cls.id))}, {"2m", number_or_null(rays.class_iou(1, cls.id))},
                           {"4m", number_or_null(rays.class_iou(2, cls.id))}, {"truth_rays", rays.truth_rays(cls.id)},
                           {"predicted_rays", rays.predicted_rays(cls.id)}};
  return {{"rayiou", number_or_null(rays.rayiou(evaluated))}, {"1m", number_or_null(rays.rayiou(0, evaluated))},
          {"2m", number_or_null(rays.rayiou(1, evaluated))}, {"4m", number_or_null(rays.rayiou(2, evaluated))},
          {"per_class", classes}, {"rays", rays.rays()}, {"origins", origins}};
}

// The variants, the outside sums and RayIoU added to an eval JSON object.
void add_extras(nlohmann::json& json, const EvalResult& r, const Ontology& ontology) {
  if (r.has_outside) json["outside"] = matrix_json(r.outside, ontology);
  if (!r.variants.empty()) {
    nlohmann::json variants = nlohmann::json::object();
    for (const VariantResult& v : r.variants) {
      nlohmann::json entry;
      if (v.absent()) {
        entry = {{"absent", std::to_string(v.scans_without_mask) + " of the " + std::to_string(r.scans) + " truth scans have no " + v.missing_mask}};
      } else {
        entry = matrix_json(v.inside, ontology);
        if (!v.variant.masks.empty()) entry["outside"] = matrix_json(v.outside, ontology);
      }
      entry["masks"] = v.variant.masks;
      variants[v.variant.key] = entry;
    }
    json["variants"] = variants;
  }
  if (r.has_rayiou) json["rayiou"] = rayiou_json(r.rays, r.rayiou_origins, ontology);
}
}  // namespace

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
  nlohmann::json json{{"scans", r.scans}, {"voxels", r.voxels}, {"geometry_iou", number(r.matrix.geometry_iou())},
                      {"miou", number(r.matrix.miou(ontology.evaluated_ids()))},
                      {"miou_classes", r.matrix.miou_class_count(ontology.evaluated_ids())}, {"class_iou", classes},
                      {"confusion_ids", ids}, {"confusion", matrix}};
  add_extras(json, r, ontology);
  return json.dump(2);
}

std::string per_scan_csv(const EvalResult& r) {
  std::ostringstream out;
  const auto cell = [&](double v) {
    if (std::isnan(v)) return std::string();
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6f", v);
    return std::string(buf);
  };
  out << "sequence,stem";
  if (r.variants.empty()) out << ",iou,miou,voxels";
  for (const VariantResult& v : r.variants) out << ',' << v.variant.key << "_iou," << v.variant.key << "_miou," << v.variant.key << "_voxels";
  out << ",rayiou,truth_occupied,predicted_occupied\n";
  for (const ScanRow& row : r.rows) {
    out << row.sequence << ',' << row.stem;
    for (const ScanRow::Figures& f : row.variants) out << ',' << cell(f.iou) << ',' << cell(f.miou) << ',' << f.voxels;
    out << ',' << cell(row.rayiou) << ',' << row.truth_occupied << ',' << row.predicted_occupied << '\n';
  }
  return out.str();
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
