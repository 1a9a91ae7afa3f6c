#pragma once
// The voxel layers of the 3D view behind one interface: each has a name, a
// key, a palette (classes, or the kinds of a difference) and builds the grid
// it shows for the current scan from what the studio has open. Adding a layer
// is one class and one line in voxel_layers().
#include <QKeySequence>
#include <QString>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "core/formats/vote_side_file.h"
#include "core/grid/occupancy_grid.h"

namespace wildocc {

class LabelEditor;
class StudioSession;

// Difference: generated labels against the truth (core/metrics/grid_diff.h).
// Edits: the edited labels against the pipeline's automatic grid.
// Prediction: OFFOcc's grid of the scan; PredictionDiff: it against the ground
// truth (the labels folder, else the synthetic truth): true positive, false
// negative, false positive, wrong class.
// Causes: the labels' wrong voxels by cause (core/metrics/error_causes.h),
// with the synthetic truth.
// Visibility: the labels' voxels by what the masks say was seen
// (core/grid/observed_voxels.h): occupied and observed, occupied but
// unobserved, observed free.
enum class VoxelSource { None, Labels, Truth, Difference, Edits, Prediction, PredictionDiff, Causes, Visibility };

// What a layer may read when it builds.
struct LayerInputs {
  StudioSession& session;
  LabelEditor& editor;
  const std::map<size_t, OccupancyGrid>& predictions;
  uint8_t highlight = 0;  // PredictionDiff: only voxels where truth or prediction is this class
};

// What a layer shows: the grid, and the status line (counts, or why nothing).
struct LayerView {
  std::optional<OccupancyGrid> grid;
  QString status;
  std::optional<VoteSideFile> vote;  // Labels: the pipeline's vote per voxel (review queue, properties)
};

class VoxelLayer {
 public:
  virtual ~VoxelLayer() = default;
  virtual VoxelSource source() const = 0;
  virtual QString id() const = 0;  // the action id's tail: "layers.voxels.<id>"
  virtual QString name() const = 0;
  virtual QKeySequence key() const = 0;
  // true: labels are kinds of a difference (the difference palette, no class filter).
  virtual bool shows_kinds() const { return false; }
  // true (with shows_kinds): the kinds are error causes (their palette).
  virtual bool shows_causes() const { return false; }
  // true (with shows_kinds): the kinds are VisibilityKinds (their palette).
  virtual bool shows_visibility() const { return false; }
  // Throws DataError / std::exception on unreadable input; the caller reports it.
  virtual LayerView build(const LayerInputs& in) const = 0;
};

// Every layer, in menu order.
const std::vector<std::unique_ptr<VoxelLayer>>& voxel_layers();
const VoxelLayer& voxel_layer(VoxelSource source);

}  // namespace wildocc
