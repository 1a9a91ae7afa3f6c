#include "core/editing/prelabel.h"

#include "core/common/error.h"
#include "core/common/folder_lock.h"
#include "core/editing/edited_labels.h"
#include "core/editing/review_campaign.h"
#include "core/formats/labels_folder.h"
#include "core/formats/occupancy_io.h"
#include "core/ontology/ontology.h"

namespace wildocc {
namespace fs = std::filesystem;

VoxelEdit prelabel_edit(const OccupancyGrid& labels, const std::vector<uint8_t>& observed, const std::vector<uint8_t>& provenance,
                        const OccupancyGrid& prediction) {
  if (prediction.size() != labels.size() || observed.size() != labels.size() || provenance.size() != labels.size())
    throw Error("pre-labels: the prediction, the mask and the provenance must match the labels' grid");
  VoxelEdit edit;
  const auto& l = labels.labels();
  const auto& p = prediction.labels();
  for (size_t v = 0; v < l.size(); ++v)
    if (l[v] == kEmpty && p[v] != kEmpty && p[v] != kIgnore && !observed[v] && provenance[v] != kManualEdit)
      edit.changes.push_back({static_cast<uint32_t>(v), kEmpty, p[v]});
  return edit;
}

PrelabelKept prelabel_kept(const OccupancyGrid& labels, const std::vector<uint8_t>& observed,
                           const std::vector<uint8_t>& provenance, const OccupancyGrid& prediction) {
  PrelabelKept kept;
  const auto& l = labels.labels();
  const auto& p = prediction.labels();
  for (size_t v = 0; v < l.size(); ++v) {
    if (p[v] == kIgnore || p[v] == l[v]) continue;
    if (provenance[v] == kManualEdit) ++kept.hand;
    else if (observed[v]) ++kept.observed;
  }
  return kept;
}

namespace {
fs::path grid_file(const fs::path& dir, const std::string& stem) {
  for (const char* ext : {".npy", ".npz"})
    if (fs::exists(dir / (stem + ext))) return dir / (stem + ext);
  return {};
}
}  // namespace

PrelabelReport prelabel_folder(const fs::path& labels, const fs::path& predictions) {
  const FolderLock lock = FolderLock::acquire(labels, "wildocc prelabel");
  const LabelsFolder folder = read_labels_folder(labels);
  const GridSpec spec = folder.grid.value_or(GridSpec::paper_default());
  const OccupancyFormat format = folder.format.value_or(OccupancyFormat::WildOcc);
  const auto prediction_format = folder_format(predictions, std::nullopt);
  const Ontology& ontology = Ontology::default_ontology();
  PrelabelReport report;
  for (const std::string& stem : labels_folder_stems(labels)) {
    const fs::path predicted = grid_file(predictions, stem);
    if (predicted.empty()) continue;
    ++report.scans;
    const uint32_t frame = static_cast<uint32_t>(std::stoul(stem));
    OccupancyGrid grid = read_occupancy(edited_path(labels, frame), format, spec, ontology);
    const std::vector<uint8_t>* observed = grid.mask("mask_lidar");
    if (!observed) {
      report.skipped.push_back(stem + ": no mask_lidar (what the LiDAR saw is unknown: generate writes it)");
      continue;
    }
    std::vector<uint8_t> provenance = read_provenance(labels, frame, grid.size());
    OccupancyIoOptions no_masks;
    no_masks.masks.emplace();
    const OccupancyGrid prediction =
        read_occupancy(predicted, prediction_format.value_or(*guess_format(predicted)), spec, ontology, no_masks);
    const PrelabelKept kept = prelabel_kept(grid, *observed, provenance, prediction);
    report.kept_observed += kept.observed;
    report.kept_hand += kept.hand;
    const VoxelEdit edit = prelabel_edit(grid, *observed, provenance, prediction);
    if (edit.empty()) continue;
    edit.apply(grid);
    for (const VoxelChange& c : edit.changes) provenance[c.index] = kAcceptedPrediction;
    save_edited_scan(labels, frame, spec, grid, provenance, format);
    ++report.scans_changed;
    report.voxels_filled += edit.size();
  }
  return report;
}

}  // namespace wildocc
