#pragma once
// The voxel editing tools of the 3D view and their panel: class palette,
// brush radius, front-most or through selection, and the rule "only relabel
// class A". Mouse input comes from SceneView's tool signals; the voxels are
// chosen by core/editing and changed through LabelEditor (undoable).
#include <QWidget>
#include <functional>
#include <vector>

#include "core/editing/voxel_edit.h"
#include "core/grid/grid_spec.h"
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

enum class EditTool { Navigate, Paint, Erase, Rectangle, Lasso, FloodFill, ColumnFill, ColumnClear, AddVoxel };

class EditTools : public QWidget {
  Q_OBJECT
 public:
  EditTools(SceneView& view, LabelEditor& editor, QWidget* parent = nullptr);

  // What the tools act on: the shown scan, its grid geometry and filter,
  // and the lock rules of the legend (read at each edit).
  void set_context(std::optional<size_t> scan, const GridSpec& spec, std::function<VoxelFilter()> filter,
                   std::function<EditRules()> locks);
  // The tool actions, one checkable group, for the Edit menu.
  const std::vector<QAction*>& tool_actions() const { return tool_actions_; }
  void set_tool(EditTool tool);
  EditTool tool() const { return tool_; }
  void set_label(uint8_t label);  // an occupancy class id
  uint8_t label() const;
  void set_radius(double voxels);
  double radius() const;
  void set_front_only(bool on);
  // The rules of the next edit: the legend's locks plus "only relabel A".
  EditRules rules() const;

 private:
  void press(const QPoint& position, Qt::KeyboardModifiers modifiers);
  void drag(const QPoint& position, Qt::KeyboardModifiers modifiers);
  void release(const QPoint& position, Qt::KeyboardModifiers modifiers);
  void dab(const QPoint& position);
  void select_polygon(const std::vector<QPoint>& polygon, bool erase);
  void click_tool(const QPoint& position, bool erase);
  QString class_name(uint8_t label) const;

  SceneView& view_;
  LabelEditor& editor_;
  std::optional<size_t> scan_;
  GridSpec spec_;
  std::function<VoxelFilter()> filter_;
  std::function<EditRules()> locks_;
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
