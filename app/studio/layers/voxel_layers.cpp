#include "app/studio/layers/voxel_layers.h"

#include <QCoreApplication>

#include "app/studio/label_editor.h"
#include "app/studio/session/studio_session.h"
#include "core/grid/observed_voxels.h"
#include "core/metrics/error_causes.h"
#include "core/metrics/grid_diff.h"
#include "core/ontology/ontology.h"

namespace wildocc {
namespace fs = std::filesystem;

namespace {
QString tr(const char* text) {
  return QCoreApplication::translate("VoxelLayer", text);
}

QString diff_status(const char* format, const DiffCounts& counts) {
  return tr(format)
      .arg(counts.count[kDiffSame])
      .arg(counts.count[kDiffMissing])
      .arg(counts.count[kDiffExtra])
      .arg(counts.count[kDiffOtherClass]);
}

class NoVoxels : public VoxelLayer {
 public:
  VoxelSource source() const override { return VoxelSource::None; }
  QString id() const override { return "none"; }
  QString name() const override { return tr("Voxels: &none"); }
  QKeySequence key() const override { return Qt::Key_N; }
  LayerView build(const LayerInputs&) const override { return {}; }
};

class TruthVoxels : public VoxelLayer {
 public:
  VoxelSource source() const override { return VoxelSource::Truth; }
  QString id() const override { return "truth"; }
  QString name() const override { return tr("Voxels: &truth"); }
  QKeySequence key() const override { return Qt::Key_T; }
  LayerView build(const LayerInputs& in) const override {
    return {in.session.read_grid(VoxelSource::Truth), {}, {}};
  }
};

// The labels as edited so far, with the pipeline's vote for the review queue.
class LabelVoxels : public VoxelLayer {
 public:
  VoxelSource source() const override { return VoxelSource::Labels; }
  QString id() const override { return "labels"; }
  QString name() const override { return tr("Voxels: generated &labels"); }
  QKeySequence key() const override { return Qt::Key_L; }
  LayerView build(const LayerInputs& in) const override {
    LayerView view{in.session.read_grid(VoxelSource::Labels), {}, {}};
    const auto file = in.session.grid_file(VoxelSource::Labels);
    if (!view.grid || !file || !fs::exists(vote_side_file_of(*file))) return view;
    try {
      // The side file's rows follow the pipeline's grid, not the edited one.
      const bool edited = in.session.editable();
      const OccupancyGrid generated =
          edited ? in.editor.automatic_grid(static_cast<size_t>(in.session.current_scan())) : *view.grid;
      view.vote = read_vote_side_file(vote_side_file_of(*file), generated);
    } catch (const std::exception& e) {
      view.status = tr("vote side file not used (no review queue): %1").arg(QString::fromStdString(e.what()));
    }
    return view;
  }
};

class DifferenceVoxels : public VoxelLayer {
 public:
  VoxelSource source() const override { return VoxelSource::Difference; }
  QString id() const override { return "difference"; }
  QString name() const override { return tr("Voxels: &difference, labels against truth"); }
  QKeySequence key() const override { return Qt::Key_D; }
  bool shows_kinds() const override { return true; }
  LayerView build(const LayerInputs& in) const override {
    const auto truth = in.session.read_grid(VoxelSource::Truth);
    const auto labels = in.session.read_grid(VoxelSource::Labels);
    if (!truth || !labels) return {{}, tr("the difference needs both the truth and a labels folder"), {}};
    DiffCounts counts;
    LayerView view{diff_grids(*truth, *labels, &counts), {}, {}};
    view.status = diff_status("labels against truth: %1 same, %2 missing, %3 extra, %4 other class", counts);
    return view;
  }
};

// Where each kind of error of the generated labels lives (eval --causes).
class CauseVoxels : public VoxelLayer {
 public:
  VoxelSource source() const override { return VoxelSource::Causes; }
  QString id() const override { return "causes"; }
  QString name() const override {
    return tr("Voxels: error &causes, labels against truth (missing red, unobservable violet, extra cyan beside / "
              "blue away, wrong class yellow)");
  }
  QKeySequence key() const override { return QKeySequence(Qt::SHIFT | Qt::Key_D); }
  bool shows_kinds() const override { return true; }
  bool shows_causes() const override { return true; }
  LayerView build(const LayerInputs& in) const override {
    const auto truth = in.session.read_grid(VoxelSource::Truth);
    const auto labels = in.session.read_grid(VoxelSource::Labels);
    if (!truth || !labels) return {{}, tr("the error causes need both the synthetic truth and a labels folder"), {}};
    // The truth's own record of what was observed, else the generated mask_lidar (generate's NNNNNN_masks.npz).
    const std::vector<uint8_t>* observed = truth->mask(kObservedMask);
    QString observed_from;
    if (!observed && (observed = labels->mask("mask_lidar")))
      observed_from = tr(" (observed: the generated mask_lidar; the truth has no mask_lidar_hits)");
    if (!observed)
      return {{}, tr("neither the truth's mask_lidar_hits nor a generated mask_lidar says what was observed: no causes"), {}};
    OccupancyGrid causes(truth->dims());
    causes.labels() = error_cause_grid(*truth, *labels, *observed);
    std::array<size_t, kErrorCauseCount> count{};
    for (uint8_t c : causes.labels()) ++count[c];
    LayerView view{std::move(causes), {}, {}};
    // The colours in the line too: the class legend beside does not name them.
    view.status = tr("labels against truth: %1 right (grey), %2 missing (red), %3 unobservable (violet), %4 extra beside "
                     "(cyan), %5 extra away (blue), %6 wrong class (yellow)")
                      .arg(count[static_cast<int>(ErrorCause::kRight)])
                      .arg(count[static_cast<int>(ErrorCause::kMissing)])
                      .arg(count[static_cast<int>(ErrorCause::kUnobservable)])
                      .arg(count[static_cast<int>(ErrorCause::kExtraBeside)])
                      .arg(count[static_cast<int>(ErrorCause::kExtraAway)])
                      .arg(count[static_cast<int>(ErrorCause::kWrongClass)]) +
                  observed_from;
    return view;
  }
};

// What the visibility masks say of the labels (else the truth): occupied
// and seen, occupied and never seen, seen free.
class VisibilityVoxels : public VoxelLayer {
 public:
  VoxelSource source() const override { return VoxelSource::Visibility; }
  QString id() const override { return "visibility"; }
  QString name() const override {
    return tr("Voxels: v&isibility (occupied and observed green, occupied unobserved magenta, observed free light blue)");
  }
  QKeySequence key() const override { return QKeySequence(Qt::SHIFT | Qt::Key_V); }
  bool shows_kinds() const override { return true; }
  bool shows_visibility() const override { return true; }
  LayerView build(const LayerInputs& in) const override {
    auto grid = in.session.read_grid(VoxelSource::Labels);
    if (!grid || grid->masks().empty()) grid = in.session.read_grid(VoxelSource::Truth);
    if (!grid) return {{}, tr("the visibility needs a labels folder (or the synthetic truth)"), {}};
    const auto observed = observed_voxels(*grid);
    if (!observed)
      return {{}, tr("no visibility masks for this scan: generate writes NNNNNN_masks.npz (not with --no-masks)"), {}};
    VisibilityCounts counts;
    LayerView view{visibility_grid(*grid, *observed, &counts), {}, {}};
    view.status = tr("visibility (LiDAR or camera): %1 occupied and observed (green), %2 occupied but unobserved "
                     "(magenta), %3 observed free (light blue)")
                      .arg(counts.occupied_observed)
                      .arg(counts.occupied_unobserved)
                      .arg(counts.observed_free);
    return view;
  }
};

class EditVoxels : public VoxelLayer {
 public:
  VoxelSource source() const override { return VoxelSource::Edits; }
  QString id() const override { return "edits"; }
  QString name() const override { return tr("Voxels: &edits against the automatic grid"); }
  QKeySequence key() const override { return Qt::Key_Z; }
  bool shows_kinds() const override { return true; }
  LayerView build(const LayerInputs& in) const override {
    if (!in.session.editable()) return {{}, tr("no edited labels for this scan"), {}};
    const auto scan = static_cast<size_t>(in.session.current_scan());
    DiffCounts counts;
    LayerView view{diff_grids(in.editor.automatic_grid(scan), in.editor.grid(scan), &counts), {}, {}};
    view.status =
        diff_status("edits against the automatic grid: %1 same, %2 removed, %3 added, %4 relabelled", counts);
    return view;
  }
};

const OccupancyGrid* prediction_of(const LayerInputs& in) {
  const auto it = in.predictions.find(static_cast<size_t>(in.session.current_scan()));
  return it == in.predictions.end() ? nullptr : &it->second;
}

const char* const kNoPrediction = "no OFFOcc prediction for this scan: Pipeline › Run OFFOcc (Ctrl+Shift+P)";

class PredictionVoxels : public VoxelLayer {
 public:
  VoxelSource source() const override { return VoxelSource::Prediction; }
  QString id() const override { return "prediction"; }
  QString name() const override { return tr("Voxels: OFFOcc &prediction"); }
  QKeySequence key() const override { return Qt::Key_Q; }
  LayerView build(const LayerInputs& in) const override {
    const OccupancyGrid* prediction = prediction_of(in);
    if (!prediction) return {{}, tr(kNoPrediction), {}};
    return {*prediction, {}, {}};
  }
};

class PredictionDiffVoxels : public VoxelLayer {
 public:
  VoxelSource source() const override { return VoxelSource::PredictionDiff; }
  QString id() const override { return "prediction_diff"; }
  QString name() const override {
    return tr("Voxels: prediction against ground truth (TP grey, FN red, FP blue, wrong class yellow)");
  }
  QKeySequence key() const override { return Qt::Key_H; }
  bool shows_kinds() const override { return true; }
  LayerView build(const LayerInputs& in) const override {
    const OccupancyGrid* predicted = prediction_of(in);
    if (!predicted) return {{}, tr(kNoPrediction), {}};
    auto reference = in.session.reference_grid(static_cast<size_t>(in.session.current_scan()));
    if (!reference) return {{}, tr("no ground truth for this scan to score the prediction against"), {}};
    OccupancyGrid truth = std::move(*reference), prediction = *predicted;
    if (in.highlight != 0)  // a table click: only voxels where either side is that class
      for (size_t v = 0; v < truth.size(); ++v)
        if (truth.labels()[v] != in.highlight && prediction.labels()[v] != in.highlight)
          truth.labels()[v] = prediction.labels()[v] = kEmpty;
    DiffCounts counts;
    LayerView view{diff_grids(truth, prediction, &counts), {}, {}};
    view.status = diff_status(
        "prediction against ground truth: %1 true positive, %2 false negative, %3 false positive, %4 wrong "
        "class",
        counts);
    return view;
  }
};
}  // namespace

const std::vector<std::unique_ptr<VoxelLayer>>& voxel_layers() {
  static const std::vector<std::unique_ptr<VoxelLayer>> layers = [] {
    std::vector<std::unique_ptr<VoxelLayer>> all;
    all.push_back(std::make_unique<TruthVoxels>());
    all.push_back(std::make_unique<LabelVoxels>());
    all.push_back(std::make_unique<DifferenceVoxels>());
    all.push_back(std::make_unique<CauseVoxels>());
    all.push_back(std::make_unique<VisibilityVoxels>());
    all.push_back(std::make_unique<NoVoxels>());
    all.push_back(std::make_unique<EditVoxels>());
    all.push_back(std::make_unique<PredictionVoxels>());
    all.push_back(std::make_unique<PredictionDiffVoxels>());
    return all;
  }();
  return layers;
}

const VoxelLayer& voxel_layer(VoxelSource source) {
  for (const auto& layer : voxel_layers())
    if (layer->source() == source) return *layer;
  return *voxel_layers().front();
}

}  // namespace wildocc
