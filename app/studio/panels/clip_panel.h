#pragma once
// The Clipping box dock: voxels outside an index box are hidden (and, like
// every hidden voxel, left alone by the edit tools); the box's voxels can be
// relabelled, cleared or given OFFOcc's prediction in one step.
#include <QWidget>
#include <array>
#include <optional>
#include <utility>

#include "core/grid/grid_spec.h"

class QCheckBox;
class QSpinBox;

namespace wildocc {

using VoxelBox = std::pair<VoxelIndex, VoxelIndex>;  // inclusive lo, hi

class ClipPanel : public QWidget {
  Q_OBJECT
 public:
  explicit ClipPanel(QWidget* parent = nullptr);
  void set_grid(const GridSpec& spec);
  // nullopt clears the clipping (the spin boxes keep their values).
  void set_box(const std::optional<VoxelBox>& box);
  // The box when clipping is on.
  const std::optional<VoxelBox>& clip_box() const { return clip_; }
  // The spin boxes' box, whether clipping is on or not (what the box edits act on).
  VoxelBox spun_box() const;
  void toggle();

 signals:
  void box_changed();
  void relabel_requested();
  void clear_requested();
  void accept_prediction_requested();

 private:
  void update_box();
  QCheckBox* check_ = nullptr;
  std::array<QSpinBox*, 6> spins_{};
  std::optional<VoxelBox> clip_;
};

}  // namespace wildocc
