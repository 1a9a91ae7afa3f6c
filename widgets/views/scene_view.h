#pragma once
// The 3D view (VTK in a QVTKOpenGLNativeWidget), in the scan's ego frame
// (+x ahead): the scan's points coloured by class, intensity or height, and
// an occupancy grid as the exposed faces of its voxels on one polydata
// (the fastest of the techniques MEASURED.md timed under software GL).
// Picking walks a ray through the grid in core, not VTK's selectors.
#include <QWidget>
#include <memory>
#include <optional>

#include "core/editing/voxel_selection.h"
#include "widgets/views/scene_layers.h"

class QImage;
class QPointF;

namespace wildocc {

class Ontology;
struct GridSpec;

class SceneView : public QWidget {
  Q_OBJECT
 public:
  explicit SceneView(QWidget* parent = nullptr);
  ~SceneView() override;

  void show_scan(const Scan& scan, const GridSpec& grid, const Ontology& ontology, uint32_t index = 0);
  void set_coloring(CloudColoring coloring);
  // The pipeline's world-frame layers, drawn through the view's SceneLayers.
  SceneLayers& layers();
  // The grid stays owned by the caller and must outlive the view's use of it;
  // nullptr clears the voxel layer.
  void show_voxels(const OccupancyGrid* grid, const GridSpec& spec, const Palette& palette);
  // `rebuild` false: applies with the next show_voxels (saves a redraw).
  void set_voxel_filter(const VoxelFilter& filter, bool rebuild = true);
  const VoxelFilter& voxel_filter() const { return filter_; }
  void set_points_visible(bool visible);
  void set_guides(const std::vector<std::vector<Eigen::Vector3f>>& polylines);
  void set_guides_visible(bool visible);
  void set_voxels_visible(bool visible);
  // Both views share one camera from now on: moving either moves both.
  void link_camera(SceneView& other);
  // The camera behind and above the sensor, looking ahead along ego +x.
  void reset_camera();
  size_t point_count() const;
  size_t voxel_face_count() const;
  size_t voxel_quad_count() const;
  // The first shown voxel under a widget position, if any.
  std::optional<VoxelHit> pick(const QPoint& position) const;
  // Renders now and returns the frame (screenshots and tests).
  QImage grab_frame();
  // Renders now (benchmarks, a brush dab's frame). Every other change
  // schedules one render for the next turn of the event loop, so a scan
  // switch that changes points, guides, window layers and voxels draws once.
  void render_frame() { render_now(); }
  // Frames its renderer has drawn, by any path (ours, the interactor's, Qt's paint).
  size_t render_count() const;
  // Schedules that one render (after changing its layers() directly).
  void request_render() { render(); }
  // The lighter grid while the camera moves (SceneLayers::set_interacting),
  // here and in linked views; the interactor switches it around each move.
  void set_interacting(bool interacting);

  // Editing: while a tool is active the left button goes to it (tool_*
  // signals) and Ctrl+wheel to tool_wheel; Alt+left, the middle and right
  // buttons and the wheel still move the camera. An Alt+left click (press and
  // release without moving) is alt_clicked, with or without a tool.
  void set_tool_active(bool active);
  bool tool_active() const;
  // The ray under a widget position, ego frame: origin and direction.
  std::pair<Eigen::Vector3d, Eigen::Vector3d> ray_at(const QPoint& position) const;
  // The current camera as core's selection tools take it (widget pixels).
  ScreenCamera screen_camera() const;
  // Where an ego point appears in the widget, by VTK's own transform
  // (tests check core's selection against it); nullopt when behind the eye.
  std::optional<QPointF> widget_position(const Eigen::Vector3d& ego) const;
  // Turns the camera to look at `target` from 6 m, keeping its direction.
  void fly_to(const Eigen::Vector3d& target);
  // A polygon drawn over the view (a lasso or rectangle being dragged); empty clears it.
  void set_outline(const std::vector<QPoint>& polygon);

 signals:
  void voxel_picked(VoxelIndex voxel);
  void tool_pressed(QPoint position, Qt::KeyboardModifiers modifiers);
  void tool_dragged(QPoint position, Qt::KeyboardModifiers modifiers);
  void tool_released(QPoint position, Qt::KeyboardModifiers modifiers);
  void tool_wheel(int steps);
  // Alt+left press and release on one spot (an Alt+drag turns the camera instead).
  void alt_clicked(QPoint position);

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  void rebuild_voxels();
  void begin_interaction();
  bool route_to_tool(QEvent* event);
  void end_interaction();
  void count_render();
  void render();  // scheduled
  void render_now();
  void render_linked();
  struct Impl;
  std::unique_ptr<Impl> impl_;
  VoxelFilter filter_;
};

}  // namespace wildocc
