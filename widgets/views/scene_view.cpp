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
#include <QMouseEvent>
#include <QTimer>
#include <QVBoxLayout>
#include <algorithm>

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
};

SceneView::SceneView(QWidget* parent) : QWidget(parent), impl_(std::make_unique<Impl>()) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  impl_->widget = new QVTKOpenGLNativeWidget(this);
  impl_->widget->setRenderWindow(impl_->window);
  layout->addWidget(impl_->widget);
  impl_->window->AddRenderer(impl_->layers.renderer());
  impl_->widget->installEventFilter(this);
  // The style fires these around every camera drag, wheel step and fly.
  vtkInteractorObserver* style = impl_->window->GetInteractor()->GetInteractorStyle();
  style->AddObserver(vtkCommand::StartInteractionEvent, this, &SceneView::begin_interaction);
  style->AddObserver(vtkCommand::EndInteractionEvent, this, &SceneView::end_interaction);
}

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

void SceneView::render() { impl_->window->Render(); }

void SceneView::render_linked() {
  for (SceneView* other : impl_->linked) {
    other->impl_->layers.renderer()->ResetCameraClippingRange();
    other->render();
  }
}

std::optional<VoxelHit> SceneView::pick(const QPoint& position) const {
  if (!impl_->grid || !impl_->spec || !impl_->layers.voxels_visible()) return std::nullopt;
  const double ratio = impl_->widget->devicePixelRatioF();
  const double x = position.x() * ratio, y = (impl_->widget->height() - 1 - position.y()) * ratio;  // VTK's y is up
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
  return first_voxel_on_ray(*impl_->grid, *impl_->spec, filter_, a, b - a);
}

bool SceneView::eventFilter(QObject* watched, QEvent* event) {
  if (watched != impl_->widget) return QWidget::eventFilter(watched, event);
  if (event->type() == QEvent::MouseButtonPress) {
    impl_->press = static_cast<QMouseEvent*>(event)->pos();
  } else if (event->type() == QEvent::MouseMove) {
    if (static_cast<QMouseEvent*>(event)->buttons() != Qt::NoButton) QTimer::singleShot(0, this, [this] { render_linked(); });
  } else if (event->type() == QEvent::Wheel) {
    QTimer::singleShot(0, this, [this] { render_linked(); });
  } else if (event->type() == QEvent::MouseButtonRelease) {
    const auto* mouse = static_cast<QMouseEvent*>(event);
    // A click, not the end of a camera drag.
    if (mouse->button() == Qt::LeftButton && (mouse->pos() - impl_->press).manhattanLength() < 4)
      if (auto hit = pick(mouse->pos())) emit voxel_picked(hit->voxel);
  }
  return QWidget::eventFilter(watched, event);
}

QImage SceneView::grab_frame() {
  render();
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
