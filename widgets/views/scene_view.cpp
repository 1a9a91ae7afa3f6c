#include "widgets/views/scene_view.h"

#include <QVTKOpenGLNativeWidget.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkCommand.h>
#include <vtkImageData.h>
#include <vtkInteractorObserver.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkNew.h>
#include <vtkRenderer.h>
#include <vtkWindowToImageFilter.h>

#include <QImage>
#include <QPointF>
#include <QPainter>
#include <QWheelEvent>
#include <vtkCamera.h>
#include <vtkMatrix4x4.h>
#include <QMouseEvent>
#include <QTimer>
#include <QVBoxLayout>
#include <algorithm>
#include <utility>

#include "core/common/process_clock.h"
#include "core/grid/grid_spec.h"

namespace wildocc {

struct SceneView::Impl {
  QVTKOpenGLNativeWidget* widget = nullptr;
  vtkNew<vtkGenericOpenGLRenderWindow> window;
  SceneLayers layers;
  const OccupancyGrid* grid = nullptr;
  const GridSpec* spec = nullptr;
  Palette palette{};
  std::vector<SceneView*> linked;
  QPoint press;
  bool tool = false, tool_drag = false;
  bool alt_press = false;  // the left press that may become an Alt+click held Alt
  bool render_pending = false;
  size_t renders = 0;
  class Outline* outline = nullptr;
};

// Paints the polygon of a lasso or rectangle over the 3D view.
class Outline : public QWidget {
 public:
  explicit Outline(QWidget* parent) : QWidget(parent) {
    setAttribute(Qt::WA_TransparentForMouseEvents);
    setAttribute(Qt::WA_NoSystemBackground);
  }
  std::vector<QPoint> polygon;

 protected:
  void paintEvent(QPaintEvent*) override {
    if (polygon.size() < 2) return;
    QPainter painter(this);
    painter.setPen(QPen(QColor(255, 230, 60), 1.5, Qt::DashLine));
    painter.setBrush(QColor(255, 230, 60, 40));
    painter.drawPolygon(polygon.data(), static_cast<int>(polygon.size()));
  }
};

SceneView::SceneView(QWidget* parent) : QWidget(parent), impl_(std::make_unique<Impl>()) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  impl_->widget = new QVTKOpenGLNativeWidget(this);
  impl_->widget->setRenderWindow(impl_->window);
  layout->addWidget(impl_->widget);
  impl_->window->AddRenderer(impl_->layers.renderer());
  impl_->widget->installEventFilter(this);
  impl_->outline = new Outline(impl_->widget);
  impl_->outline->hide();
  // The style fires these around every camera drag, wheel step and fly.
  vtkInteractorObserver* style = impl_->window->GetInteractor()->GetInteractorStyle();
  style->AddObserver(vtkCommand::StartInteractionEvent, this, &SceneView::begin_interaction);
  style->AddObserver(vtkCommand::EndInteractionEvent, this, &SceneView::end_interaction);
  impl_->layers.renderer()->AddObserver(vtkCommand::EndEvent, this, &SceneView::count_render);
}

void SceneView::count_render() {
  ++impl_->renders;
  // The first frame with voxels drawn on screen (WILDOCC_STARTUP_TIMES).
  static bool reported = false;
  if (!reported && isVisible() && impl_->layers.voxel_quad_count() > 0) {
    reported = true;
    report_startup_moment("first voxel frame");
  }
}
size_t SceneView::render_count() const { return impl_->renders; }

void SceneView::set_interacting(bool interacting) {
  impl_->layers.set_interacting(interacting);
  for (SceneView* other : impl_->linked) other->impl_->layers.set_interacting(interacting);
}

void SceneView::begin_interaction() { set_interacting(true); }

void SceneView::end_interaction() {
  set_interacting(false);
  render();
  render_linked();
}

SceneView::~SceneView() = default;

SceneLayers& SceneView::layers() { return impl_->layers; }

void SceneView::show_scan(const Scan& scan, const GridSpec& grid, const Ontology& ontology, uint32_t index) {
  impl_->layers.set_scan(scan, grid, ontology, index);
  render();
}

void SceneView::set_coloring(CloudColoring coloring) {
  impl_->layers.set_coloring(coloring);
  render();
}

void SceneView::show_voxels(const OccupancyGrid* grid, const GridSpec& spec, const Palette& palette) {
  impl_->grid = grid;
  impl_->spec = &spec;
  impl_->palette = palette;
  rebuild_voxels();
}

void SceneView::set_voxel_filter(const VoxelFilter& filter, bool rebuild) {
  filter_ = filter;
  if (rebuild) rebuild_voxels();
}

void SceneView::rebuild_voxels() {
  impl_->layers.set_voxels(impl_->spec ? impl_->grid : nullptr, impl_->spec ? *impl_->spec : GridSpec{}, impl_->palette, filter_);
  render();
}

void SceneView::link_camera(SceneView& other) {
  other.impl_->layers.renderer()->SetActiveCamera(impl_->layers.renderer()->GetActiveCamera());
  impl_->linked.push_back(&other);
  other.impl_->linked.push_back(this);
  other.render();
}

void SceneView::set_points_visible(bool visible) {
  impl_->layers.set_points_visible(visible);
  render();
}

void SceneView::set_guides(const std::vector<std::vector<Eigen::Vector3f>>& polylines) {
  impl_->layers.set_guides(polylines);
  render();
}

void SceneView::set_guides_visible(bool visible) {
  impl_->layers.set_guides_visible(visible);
  render();
}

void SceneView::set_voxels_visible(bool visible) {
  impl_->layers.set_voxels_visible(visible);
  render();
}

void SceneView::reset_camera() {
  impl_->layers.reset_camera();
  render();
  render_linked();
}

size_t SceneView::point_count() const { return impl_->layers.point_count(); }
size_t SceneView::voxel_face_count() const { return impl_->layers.voxel_face_count(); }
size_t SceneView::voxel_quad_count() const { return impl_->layers.voxel_quad_count(); }

void SceneView::render() {
  if (std::exchange(impl_->render_pending, true)) return;
  QTimer::singleShot(0, this, [this] {
    if (impl_->render_pending) render_now();
  });
}

void SceneView::render_now() {
  impl_->render_pending = false;
  impl_->window->Render();
}

void SceneView::render_linked() {
  for (SceneView* other : impl_->linked) {
    other->impl_->layers.renderer()->ResetCameraClippingRange();
    other->render();
  }
}

std::optional<VoxelHit> SceneView::pick(const QPoint& position) const {
  if (!impl_->grid || !impl_->spec || !impl_->layers.voxels_visible()) return std::nullopt;
  const auto [origin, direction] = ray_at(position);
  return first_voxel_on_ray(*impl_->grid, *impl_->spec, filter_, origin, direction);
}

bool SceneView::eventFilter(QObject* watched, QEvent* event) {
  if (watched != impl_->widget) return QWidget::eventFilter(watched, event);
  if (event->type() == QEvent::Resize) impl_->outline->setGeometry(impl_->widget->rect());
  if (impl_->tool && route_to_tool(event)) return true;
  if (event->type() == QEvent::MouseButtonPress) {
    const auto* mouse = static_cast<QMouseEvent*>(event);
    impl_->press = mouse->pos();
    impl_->alt_press = mouse->button() == Qt::LeftButton && (mouse->modifiers() & Qt::AltModifier);
  } else if (event->type() == QEvent::MouseMove) {
    if (static_cast<QMouseEvent*>(event)->buttons() != Qt::NoButton) QTimer::singleShot(0, this, [this] { render_linked(); });
  } else if (event->type() == QEvent::Wheel) {
    QTimer::singleShot(0, this, [this] { render_linked(); });
  } else if (event->type() == QEvent::MouseButtonRelease) {
    const auto* mouse = static_cast<QMouseEvent*>(event);
    // A click, not the end of a camera drag.
    if (mouse->button() == Qt::LeftButton && (mouse->pos() - impl_->press).manhattanLength() < 4) {
      if (auto hit = pick(mouse->pos())) emit voxel_picked(hit->voxel);
      if (impl_->alt_press) emit alt_clicked(mouse->pos());
    }
    impl_->alt_press = false;
  }
  return QWidget::eventFilter(watched, event);
}

bool SceneView::route_to_tool(QEvent* event) {
  switch (event->type()) {
    case QEvent::MouseButtonPress: {
      const auto* m = static_cast<QMouseEvent*>(event);
      if (m->button() != Qt::LeftButton || (m->modifiers() & Qt::AltModifier)) return false;
      impl_->tool_drag = true;
      emit tool_pressed(m->pos(), m->modifiers());
      return true;
    }
    case QEvent::MouseMove: {
      const auto* m = static_cast<QMouseEvent*>(event);
      if (!impl_->tool_drag) return false;
      emit tool_dragged(m->pos(), m->modifiers());
      return true;
    }
    case QEvent::MouseButtonRelease: {
      const auto* m = static_cast<QMouseEvent*>(event);
      if (m->button() != Qt::LeftButton || !impl_->tool_drag) return false;
      impl_->tool_drag = false;
      emit tool_released(m->pos(), m->modifiers());
      return true;
    }
    case QEvent::Wheel: {
      const auto* w = static_cast<QWheelEvent*>(event);
      if (!(w->modifiers() & Qt::ControlModifier)) return false;
      emit tool_wheel(w->angleDelta().y() > 0 ? 1 : -1);
      return true;
    }
    default: return false;
  }
}

void SceneView::set_tool_active(bool active) {
  impl_->tool = active;
  impl_->tool_drag = false;
  impl_->widget->setCursor(active ? Qt::CrossCursor : Qt::ArrowCursor);
}

bool SceneView::tool_active() const { return impl_->tool; }

std::pair<Eigen::Vector3d, Eigen::Vector3d> SceneView::ray_at(const QPoint& position) const {
  const double ratio = impl_->widget->devicePixelRatioF();
  // The pixel's centre; VTK's display y is up. ScreenCamera::project uses the same mapping.
  const double x = (position.x() + 0.5) * ratio, y = (impl_->widget->height() - position.y() - 0.5) * ratio;
  double near_point[4], far_point[4];
  vtkRenderer* r = impl_->layers.renderer();
  r->SetDisplayPoint(x, y, 0.0);
  r->DisplayToWorld();
  r->GetWorldPoint(near_point);
  r->SetDisplayPoint(x, y, 1.0);
  r->DisplayToWorld();
  r->GetWorldPoint(far_point);
  const Eigen::Vector3d a(near_point[0] / near_point[3], near_point[1] / near_point[3], near_point[2] / near_point[3]);
  const Eigen::Vector3d b(far_point[0] / far_point[3], far_point[1] / far_point[3], far_point[2] / far_point[3]);
  return {a, b - a};
}

ScreenCamera SceneView::screen_camera() const {
  ScreenCamera out;
  out.width = std::max(1, impl_->widget->width());
  out.height = std::max(1, impl_->widget->height());
  vtkCamera* camera = impl_->layers.renderer()->GetActiveCamera();
  vtkMatrix4x4* m = camera->GetCompositeProjectionTransformMatrix(static_cast<double>(out.width) / out.height, -1, 1);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) out.ego_to_clip(r, c) = m->GetElement(r, c);
  double eye[3];
  camera->GetPosition(eye);
  out.eye = Eigen::Vector3d(eye[0], eye[1], eye[2]);
  return out;
}

std::optional<QPointF> SceneView::widget_position(const Eigen::Vector3d& ego) const {
  vtkRenderer* r = impl_->layers.renderer();
  r->SetWorldPoint(ego.x(), ego.y(), ego.z(), 1.0);
  r->WorldToView();
  double view[3];
  r->GetViewPoint(view);
  double eye[3];
  r->GetActiveCamera()->GetPosition(eye);
  double direction[3];
  r->GetActiveCamera()->GetDirectionOfProjection(direction);
  if ((ego.x() - eye[0]) * direction[0] + (ego.y() - eye[1]) * direction[1] + (ego.z() - eye[2]) * direction[2] <= 0)
    return std::nullopt;
  r->ViewToDisplay();
  double display[3];
  r->GetDisplayPoint(display);
  const double ratio = impl_->widget->devicePixelRatioF();
  return QPointF(display[0] / ratio, impl_->widget->height() - display[1] / ratio);
}

void SceneView::fly_to(const Eigen::Vector3d& target) {
  vtkCamera* camera = impl_->layers.renderer()->GetActiveCamera();
  double position[3], focal[3];
  camera->GetPosition(position);
  camera->GetFocalPoint(focal);
  Eigen::Vector3d direction(focal[0] - position[0], focal[1] - position[1], focal[2] - position[2]);
  direction.normalize();
  const Eigen::Vector3d eye = target - 6.0 * direction;
  camera->SetFocalPoint(target.x(), target.y(), target.z());
  camera->SetPosition(eye.x(), eye.y(), eye.z());
  impl_->layers.renderer()->ResetCameraClippingRange();
  render();
  render_linked();
}

void SceneView::set_outline(const std::vector<QPoint>& polygon) {
  impl_->outline->polygon = polygon;
  impl_->outline->setGeometry(impl_->widget->rect());
  impl_->outline->setVisible(!polygon.empty());
  impl_->outline->raise();
  impl_->outline->update();
}

QImage SceneView::grab_frame() {
  render_now();
  vtkNew<vtkWindowToImageFilter> capture;
  capture->SetInput(impl_->window);
  capture->SetInputBufferTypeToRGB();
  capture->ReadFrontBufferOff();
  capture->Update();
  vtkImageData* image = capture->GetOutput();
  int dims[3];
  image->GetDimensions(dims);
  QImage frame(dims[0], dims[1], QImage::Format_RGB888);
  const auto* data = static_cast<const unsigned char*>(image->GetScalarPointer());
  for (int y = 0; y < dims[1]; ++y)  // VTK's rows run bottom-up
    std::copy(data + static_cast<size_t>(y) * dims[0] * 3, data + static_cast<size_t>(y + 1) * dims[0] * 3,
              frame.scanLine(dims[1] - 1 - y));
  return frame;
}

}  // namespace wildocc
