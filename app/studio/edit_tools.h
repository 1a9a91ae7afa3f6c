#pragma once
// The voxel editing tools of the 3D view and their panel: class palette,
// brush radius, front-most or through selection, and the rule "only relabel
// class A". Mouse input comes from SceneView's tool signals; the voxels are
// chosen by core/editing and changed through LabelEditor (undoable). Every
// tool edits only what the view shows: rules() carries the view's filter and
// core's make_label_edit / make_prediction_edit enforce it.
#include <QWidget>
#include <functional>
#include <vector>

#include "core/editing/voxel_edit.h"
#include "core/grid/grid_spec.h"
#include "core/grid/occupancy_grid.h"
#include "core/grid/voxel_geometry.h"

class QAction;
class QActionGroup;
class QComboBox;
class QDoubleSpinBox;
class QCheckBox;
class QLabel;

namespace wildocc {

class SceneView;
class LabelEditor;

enum class EditTool {
  Navigate,
  Paint,
  Erase,
  Rectangle,
  Lasso,
  FloodFill,
  ColumnFill,
  ColumnClear,
  AddVoxel,
  Eyedropper,        // a click picks the class under the cursor (also Alt+click in any tool)
  AcceptPrediction,  // a brush whose voxels take OFFOcc's prediction
};

class EditTools : public QWidget {
  Q_OBJECT
 public:
  EditTools(SceneView& view, LabelEditor& editor, QWidget* parent = nullptr);

  // What the tools act on: the shown scan, its grid geometry and filter,
  // and the lock rules of the legend (read at each edit).
  // `not_editable`: what a tool says when used with no scan to edit (read-only, and why).
  void set_context(std::optional<size_t> scan, const GridSpec& spec, std::function<VoxelFilter()> filter,
                   std::function<EditRules()> locks, const QString& not_editable = {});
  // OFFOcc's prediction of the shown scan, read at each edit; nullptr (or no
  // source) when there is none: the prediction tools then say so and do nothing.
  void set_prediction_source(std::function<const OccupancyGrid*()> prediction);
  // The tool actions, one checkable group, for the Edit menu.
  const std::vector<QAction*>& tool_actions() const { return tool_actions_; }
  void set_tool(EditTool tool);
  EditTool tool() const { return tool_; }
  void set_label(uint8_t label);  // an occupancy class id
  uint8_t label() const;
  void set_radius(double voxels);
  double radius() const;
  void set_front_only(bool on);
  // The rules of the next edit: the legend's locks, "only relabel A", and the
  // view's filter (hidden classes, z-slice, clipping box), so that an edit
  // built with them changes only what the labeller sees.
  EditRules rules() const;
  // The voxels of the inclusive index box take the prediction (occupied or
  // empty) under rules(), as one undo step of provenance kAcceptedPrediction.
  // False, with message() saying why, when nothing changed.
  bool accept_prediction_in_box(VoxelIndex lo, VoxelIndex hi);
  // Ends a brush stroke in progress (one undo step) and draws the grid whole again.
  void finish_stroke(const QString& text = {});

 signals:
  // What a tool did or why it did nothing (for the status bar; also the panel's hint).
  void message(const QString& text);

 private:
  // A labels scan is shown and open for editing.
  bool editable() const;
  void press(const QPoint& position, Qt::KeyboardModifiers modifiers);
  void drag(const QPoint& position, Qt::KeyboardModifiers modifiers);
  void release(const QPoint& position, Qt::KeyboardModifiers modifiers);
  void press_tool(const QPoint& position, Qt::KeyboardModifiers modifiers);
  void drag_tool(const QPoint& position, Qt::KeyboardModifiers modifiers);
  void release_tool(const QPoint& position, Qt::KeyboardModifiers modifiers);
  template <typename Work>
  void guarded(Work&& work);
  void begin_stroke(uint8_t provenance);
  void dab(const QPoint& position);
  void select_polygon(const std::vector<QPoint>& polygon, bool erase);
  void click_tool(const QPoint& position, bool erase);
  // The class of the first shown voxel under the cursor becomes the label.
  void eyedrop(const QPoint& position);
  // The voxel the brush is centred on: the first shown one under the cursor,
  // in the labels or in `prediction` (when given), whichever is nearer.
  std::optional<VoxelIndex> brush_center(const QPoint& position, const OccupancyGrid* prediction) const;
  const OccupancyGrid* prediction() const;
  void tell(const QString& text);
  QString class_name(uint8_t label) const;

  SceneView& view_;
  LabelEditor& editor_;
  std::optional<size_t> scan_;
  QString not_editable_;  // what a tool used now says (read-only and by whom, or no labels layer)
  GridSpec spec_;
  std::function<VoxelFilter()> filter_;
  std::function<EditRules()> locks_;
  std::function<const OccupancyGrid*()> prediction_;
  EditTool tool_ = EditTool::Navigate;
  std::vector<QAction*> tool_actions_;
  QComboBox* classes_ = nullptr;
  QComboBox* only_from_ = nullptr;
  QDoubleSpinBox* radius_ = nullptr;
  QCheckBox* front_only_ = nullptr;
  QLabel* hint_ = nullptr;
  std::vector<QPoint> polygon_;
};

}  // namespace wildocc
