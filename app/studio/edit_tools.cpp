#include "app/studio/edit_tools.h"

#include <QAction>
#include <QActionGroup>
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QLabel>

#include "app/studio/counted.h"
#include "app/studio/label_editor.h"
#include "core/editing/edited_labels.h"
#include "core/editing/voxel_selection.h"
#include "core/ontology/ontology.h"
#include "widgets/views/scene_view.h"

namespace wildocc {

namespace {
struct ToolInfo {
  EditTool tool;
  const char* name;
  QKeySequence key;
  const char* hint;
};
const ToolInfo kTools[] = {
    {EditTool::Navigate, "&Navigate", QKeySequence(Qt::Key_Escape), "Left button turns the camera; a click shows a voxel's properties."},
    {EditTool::Paint, "&Paint brush", QKeySequence(Qt::Key_K), "Drag to paint voxels with the class; Ctrl+wheel sizes the brush."},
    {EditTool::Erase, "&Erase brush", QKeySequence(Qt::Key_E), "Drag to clear voxels; Ctrl+wheel sizes the brush."},
    {EditTool::Rectangle, "&Rectangle select", QKeySequence(Qt::Key_X), "Drag a rectangle: its voxels take the class (Shift: cleared)."},
    {EditTool::Lasso, "&Lasso select", QKeySequence(Qt::Key_Y), "Draw a lasso: its voxels take the class (Shift: cleared)."},
    {EditTool::FloodFill, "&Flood fill", QKeySequence(Qt::Key_V), "Click: the connected voxels of that class take the class (Shift: cleared)."},
    {EditTool::ColumnFill, "Fill &column", QKeySequence(Qt::Key_U), "Click: the column from its lowest to its highest voxel takes the class."},
    {EditTool::ColumnClear, "Clear c&olumn", QKeySequence(Qt::SHIFT | Qt::Key_U), "Click: the whole column is cleared."},
    {EditTool::AddVoxel, "&Add voxel on surface", QKeySequence(Qt::Key_M), "Click a voxel face: a voxel of the class is added in front of it."},
    {EditTool::Eyedropper, "E&yedropper", QKeySequence(Qt::Key_I), "Click a voxel: its class becomes the class (Alt+click does it in any tool)."},
    {EditTool::AcceptPrediction, "Accept &prediction brush", QKeySequence(Qt::SHIFT | Qt::Key_K),
     "Drag: voxels under the brush take OFFOcc's prediction, occupied or empty; Ctrl+wheel sizes the brush."},
};
}  // namespace

EditTools::EditTools(SceneView& view, LabelEditor& editor, QWidget* parent) : QWidget(parent), view_(view), editor_(editor) {
  auto* form = new QFormLayout(this);
  classes_ = new QComboBox(this);
  only_from_ = new QComboBox(this);
  only_from_->addItem(tr("any class"), -1);
  const Ontology& ontology = Ontology::default_ontology();
  for (const auto& cls : ontology.occupancy_classes()) {
    if (cls.id == kEmpty || cls.id == kIgnore) continue;
    QPixmap swatch(12, 12);
    swatch.fill(QColor(cls.color[0], cls.color[1], cls.color[2]));
    classes_->addItem(QIcon(swatch), QString("%1  %2").arg(classes_->count() + 1).arg(QString::fromStdString(cls.name)), cls.id);
    only_from_->addItem(QIcon(swatch), QString::fromStdString(cls.name), cls.id);
  }
  classes_->setFocusPolicy(Qt::NoFocus);
  only_from_->setFocusPolicy(Qt::NoFocus);
  radius_ = new QDoubleSpinBox(this);
  radius_->setRange(0.5, 25.0);
  radius_->setSingleStep(0.5);
  radius_->setValue(2.0);
  radius_->setSuffix(tr(" voxels"));
  radius_->setFocusPolicy(Qt::ClickFocus);
  front_only_ = new QCheckBox(tr("front-most voxels only"), this);
  front_only_->setChecked(true);
  front_only_->setFocusPolicy(Qt::NoFocus);
  hint_ = new QLabel(this);
  hint_->setWordWrap(true);
  form->addRow(tr("class (1–8)"), classes_);
  form->addRow(tr("only relabel"), only_from_);
  form->addRow(tr("brush radius"), radius_);
  form->addRow(front_only_);
  form->addRow(hint_);

  auto* group = new QActionGroup(this);
  for (const auto& info : kTools) {
    QAction* a = new QAction(tr(info.name), this);
    a->setCheckable(true);
    a->setShortcut(info.key);
    a->setData(static_cast<int>(info.tool));
    a->setToolTip(tr(info.hint));
    connect(a, &QAction::triggered, this, [this, tool = info.tool] { set_tool(tool); });
    group->addAction(a);
    tool_actions_.push_back(a);
  }
  set_tool(EditTool::Navigate);
  // However a stroke ends (release, a scan switch, Ctrl+Z or Ctrl+S mid-drag), the view leaves its stroke
  // mode.
  connect(&editor_, &LabelEditor::stroke_ended, this, [this] {
    view_.layers().end_stroke();
    view_.render_frame();
  });
  connect(&view_, &SceneView::tool_pressed, this, &EditTools::press);
  connect(&view_, &SceneView::tool_dragged, this, &EditTools::drag);
  connect(&view_, &SceneView::tool_released, this, &EditTools::release);
  connect(&view_, &SceneView::tool_wheel, this, [this](int steps) { set_radius(radius() * (steps > 0 ? 1.25 : 0.8)); });
  connect(&view_, &SceneView::alt_clicked, this, &EditTools::eyedrop);
}

void EditTools::set_context(std::optional<size_t> scan, const GridSpec& spec,
                            std::function<VoxelFilter()> filter, std::function<EditRules()> locks,
                            const QString& not_editable) {
  scan_ = scan;
  not_editable_ = not_editable;
  spec_ = spec;
  filter_ = std::move(filter);
  locks_ = std::move(locks);
}

void EditTools::set_prediction_source(std::function<const OccupancyGrid*()> prediction) {
  prediction_ = std::move(prediction);
}

const OccupancyGrid* EditTools::prediction() const {
  const OccupancyGrid* grid = prediction_ ? prediction_() : nullptr;
  // A grid of other dims cannot be walked with this scan's geometry.
  return grid && grid->dims() == spec_.dims ? grid : nullptr;
}

void EditTools::tell(const QString& text) {
  hint_->setText(text);
  emit message(text);
}

void EditTools::set_tool(EditTool tool) {
  tool_ = tool;
  for (QAction* a : tool_actions_) a->setChecked(a->data().toInt() == static_cast<int>(tool));
  for (const auto& info : kTools)
    if (info.tool == tool) hint_->setText(tr(info.hint) + (tool == EditTool::Navigate ? QString() : tr(" Alt+drag turns the camera; Alt+click picks the class.")));
  if (tool == EditTool::AcceptPrediction && scan_ && !prediction())
    hint_->setText(hint_->text() + tr(" No OFFOcc prediction for this scan yet (Pipeline › Run OFFOcc)."));
  view_.set_tool_active(tool != EditTool::Navigate);
  finish_stroke();
  polygon_.clear();
  view_.set_outline({});
}

void EditTools::set_label(uint8_t label) {
  const int row = classes_->findData(label);
  if (row >= 0) classes_->setCurrentIndex(row);
}

uint8_t EditTools::label() const { return static_cast<uint8_t>(classes_->currentData().toInt()); }
void EditTools::set_radius(double voxels) { radius_->setValue(voxels); }
double EditTools::radius() const { return radius_->value(); }
void EditTools::set_front_only(bool on) { front_only_->setChecked(on); }

EditRules EditTools::rules() const {
  EditRules rules = locks_ ? locks_() : EditRules{};
  if (filter_) rules.view = filter_();
  if (const int from = only_from_->currentData().toInt(); from >= 0) rules.only_from = static_cast<uint8_t>(from);
  return rules;
}

QString EditTools::class_name(uint8_t label) const {
  const OccupancyClass* cls = Ontology::default_ontology().find_occupancy(label);
  return cls ? QString::fromStdString(cls->name) : QString::number(label);
}

bool EditTools::accept_prediction_in_box(VoxelIndex lo, VoxelIndex hi) {
  if (!editable()) {
    tell(tr("accepting the prediction works on the generated labels layer (L) of an opened labels folder"));
    return false;
  }
  const OccupancyGrid* predicted = prediction();
  if (!predicted) {
    tell(tr("no OFFOcc prediction for this scan: Pipeline › Run OFFOcc (Ctrl+Shift+P)"));
    return false;
  }
  VoxelEdit edit = make_prediction_edit(editor_.grid(*scan_), *predicted, select_box(spec_, lo, hi), rules());
  const size_t count = edit.size();
  if (!editor_.apply({{*scan_, std::move(edit)}}, tr("Accept prediction in box"), kAcceptedPrediction)) {
    tell(tr("the box's shown voxels already agree with the prediction"));
    return false;
  }
  tell(tr("%1 of the box took the prediction").arg(counted(count, tr("voxel"), tr("voxels"))));
  return true;
}

bool EditTools::editable() const { return scan_ && editor_.is_open() && editor_.has_file(*scan_); }

// The mouse slots come from the view's event handling: nothing may escape
// them (a scan whose file fails to read, a full disk); the user is told.
template <typename Work>
void EditTools::guarded(Work&& work) {
  try {
    work();
  } catch (const std::exception& e) {
    if (editor_.stroking()) finish_stroke();
    tell(tr("the edit failed: %1").arg(QString::fromStdString(e.what())));
  }
}

void EditTools::begin_stroke(uint8_t provenance) {
  editor_.begin_stroke(*scan_, provenance);
  view_.layers().begin_stroke();  // a heavy grid draws its stroke light (SceneLayers)
}

void EditTools::finish_stroke(const QString& text) {
  if (!editor_.stroking()) return;
  editor_.end_stroke(text.isEmpty() ? tr("Brush") : text);  // stroke_ended redraws the view
}

void EditTools::press(const QPoint& position, Qt::KeyboardModifiers modifiers) {
  guarded([&] { press_tool(position, modifiers); });
}

void EditTools::drag(const QPoint& position, Qt::KeyboardModifiers modifiers) {
  guarded([&] { drag_tool(position, modifiers); });
}

void EditTools::release(const QPoint& position, Qt::KeyboardModifiers modifiers) {
  guarded([&] { release_tool(position, modifiers); });
}

void EditTools::press_tool(const QPoint& position, Qt::KeyboardModifiers modifiers) {
  if (!editable()) {
    if (tool_ != EditTool::Navigate && !not_editable_.isEmpty())
      tell(not_editable_);  // never silently nothing
    return;
  }
  switch (tool_) {
    case EditTool::Paint:
    case EditTool::Erase:
      begin_stroke(kManualEdit);
      dab(position);
      break;
    case EditTool::AcceptPrediction:
      if (!prediction()) {
        tell(tr("no OFFOcc prediction for this scan: Pipeline › Run OFFOcc (Ctrl+Shift+P)"));
        return;
      }
      begin_stroke(kAcceptedPrediction);
      dab(position);
      break;
    case EditTool::Rectangle:
    case EditTool::Lasso:
      polygon_ = {position};
      break;
    case EditTool::Eyedropper: eyedrop(position); break;
    default: click_tool(position, modifiers & Qt::ShiftModifier); break;
  }
}

void EditTools::drag_tool(const QPoint& position, Qt::KeyboardModifiers) {
  if (editor_.stroking()) {
    dab(position);
  } else if (tool_ == EditTool::Rectangle && !polygon_.empty()) {
    const QPoint a = polygon_.front();
    view_.set_outline({a, {position.x(), a.y()}, position, {a.x(), position.y()}});
  } else if (tool_ == EditTool::Lasso && !polygon_.empty()) {
    if (position != polygon_.back()) polygon_.push_back(position);
    view_.set_outline(polygon_);
  }
}

void EditTools::release_tool(const QPoint& position, Qt::KeyboardModifiers modifiers) {
  if (editor_.stroking()) {
    finish_stroke(tool_ == EditTool::Paint    ? tr("Paint %1").arg(class_name(label()))
                  : tool_ == EditTool::Erase ? tr("Erase")
                                             : tr("Accept prediction"));
    return;
  }
  if (polygon_.empty()) return;
  std::vector<QPoint> polygon = polygon_;
  if (tool_ == EditTool::Rectangle) {
    const QPoint a = polygon_.front();
    polygon = {a, {position.x(), a.y()}, position, {a.x(), position.y()}};
  } else {
    polygon.push_back(position);
  }
  polygon_.clear();
  view_.set_outline({});
  select_polygon(polygon, modifiers & Qt::ShiftModifier);
}

std::optional<VoxelIndex> EditTools::brush_center(const QPoint& position, const OccupancyGrid* predicted) const {
  const auto [origin, direction] = view_.ray_at(position);
  const VoxelFilter filter = filter_();
  auto hit = first_voxel_on_ray(editor_.grid(*scan_), spec_, filter, origin, direction);
  // The prediction may show a voxel the labels lack: the brush reaches it too.
  if (predicted)
    if (const auto p = first_voxel_on_ray(*predicted, spec_, filter, origin, direction); p && (!hit || p->distance < hit->distance))
      hit = p;
  if (!hit) return std::nullopt;
  return hit->voxel;
}

void EditTools::dab(const QPoint& position) {
  const OccupancyGrid* predicted = tool_ == EditTool::AcceptPrediction ? prediction() : nullptr;
  if (tool_ == EditTool::AcceptPrediction && !predicted) return;
  const auto v = brush_center(position, predicted);
  if (!v) return;
  const OccupancyGrid& grid = editor_.grid(*scan_);
  const auto voxels = select_sphere(spec_, spec_.center((*v)[0], (*v)[1], (*v)[2]), radius());
  editor_.stroke_dab(predicted ? make_prediction_edit(grid, *predicted, voxels, rules())
                               : make_label_edit(grid, voxels, tool_ == EditTool::Erase ? kEmpty : label(), rules(), true));
}

void EditTools::eyedrop(const QPoint& position) {
  if (!editable()) {
    if (tool_ == EditTool::Eyedropper) tell(tr("the eyedropper reads the generated labels layer (L) of an opened labels folder"));
    return;
  }
  const auto v = brush_center(position, nullptr);
  if (!v) {
    tell(tr("Eyedropper: no shown voxel under the cursor"));
    return;
  }
  const uint8_t picked = editor_.grid(*scan_).at((*v)[0], (*v)[1], (*v)[2]);
  if (classes_->findData(picked) < 0) return;  // not a class of the palette (cannot happen for a shown voxel)
  set_label(picked);
  tell(tr("Eyedropper: the class is now %1").arg(class_name(picked)));
}

void EditTools::select_polygon(const std::vector<QPoint>& polygon, bool erase) {
  std::vector<Eigen::Vector2d> points;
  for (const QPoint& p : polygon) points.emplace_back(p.x(), p.y());
  const OccupancyGrid& grid = editor_.grid(*scan_);
  const auto voxels = select_in_polygon(grid, spec_, filter_(), view_.screen_camera(), points, front_only_->isChecked());
  const uint8_t target = erase ? kEmpty : label();
  const QString what = tool_ == EditTool::Rectangle ? tr("Rectangle") : tr("Lasso");
  editor_.apply({{*scan_, make_label_edit(grid, voxels, target, rules(), true)}},
                erase ? tr("%1: clear").arg(what) : tr("%1: %2").arg(what, class_name(target)));
}

void EditTools::click_tool(const QPoint& position, bool erase) {
  const OccupancyGrid& grid = editor_.grid(*scan_);
  const auto [origin, direction] = view_.ray_at(position);
  const VoxelFilter filter = filter_();
  if (tool_ == EditTool::AddVoxel) {
    if (const auto v = voxel_before_hit(grid, spec_, filter, origin, direction)) {
      const auto index = static_cast<uint32_t>(spec_.linear_index((*v)[0], (*v)[1], (*v)[2]));
      editor_.apply({{*scan_, make_label_edit(grid, {index}, label(), rules(), false)}}, tr("Add %1 voxel").arg(class_name(label())));
    }
    return;
  }
  const auto hit = first_voxel_on_ray(grid, spec_, filter, origin, direction);
  if (!hit) return;
  const VoxelIndex& v = hit->voxel;
  if (tool_ == EditTool::FloodFill) {
    const uint8_t target = erase ? kEmpty : label();
    editor_.apply({{*scan_, make_label_edit(grid, flood_fill(grid, spec_, v, filter), target, rules(), true)}},
                  erase ? tr("Flood clear") : tr("Flood fill %1").arg(class_name(target)));
  } else if (tool_ == EditTool::ColumnFill) {
    editor_.apply({{*scan_, make_label_edit(grid, select_column(grid, spec_, v[0], v[1], false), label(), rules(), false)}},
                  tr("Fill column with %1").arg(class_name(label())));
  } else if (tool_ == EditTool::ColumnClear) {
    editor_.apply({{*scan_, make_label_edit(grid, select_column(grid, spec_, v[0], v[1], true), kEmpty, rules(), true)}},
                  tr("Clear column"));
  }
}

}  // namespace wildocc
