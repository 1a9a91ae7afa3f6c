#include "widgets/views/scene_view.h"

#include <QVTKOpenGLNativeWidget.h>
#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowToImageFilter.h>
#include <vtkImageData.h>
#include <vtkCellData.h>
#include <vtkRenderWindowInteractor.h>

#include <QMouseEvent>
#include <QTimer>

#include <QImage>
#include <QVBoxLayout>
#include <algorithm>

#include "core/grid/grid_spec.h"
#include "core/ontology/ontology.h"

namespace wildocc {

struct SceneView::Impl {
  QVTKOpenGLNativeWidget* widget = nullptr;
  vtkNew<vtkGenericOpenGLRenderWindow> window;
  vtkNew<vtkRenderer> renderer;
  vtkNew<vtkPolyData> cloud;
  vtkNew<vtkPolyDataMapper> mapper;
  vtkNew<vtkActor> actor;
  vtkNew<vtkPolyData> voxels;
  vtkNew<vtkPolyDataMapper> voxel_mapper;
  vtkNew<vtkActor> voxel_actor;
  Scan scan;
  std::vector<Eigen::Vector3f> ego;
  const Ontology* ontology = nullptr;
  const OccupancyGrid* grid = nullptr;
  const GridSpec* spec = nullptr;
  Palette palette{};
  std::vector<SceneView*> linked;
  size_t faces = 0;
  QPoint press;
};

SceneView::SceneView(QWidget* parent) : QWidget(parent), impl_(std::make_unique<Impl>()) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  impl_->widget = new QVTKOpenGLNativeWidget(this);
  impl_->widget->setRenderWindow(impl_->window);
  layout->addWidget(impl_->widget);
  impl_->window->AddRenderer(impl_->renderer);
  impl_->renderer->SetBackground(0.10, 0.11, 0.13);
  impl_->mapper->SetInputData(impl_->cloud);
  impl_->mapper->SetColorModeToDirectScalars();
  impl_->mapper->SetScalarModeToUsePointData();
  impl_->actor->SetMapper(impl_->mapper);
  impl_->actor->GetProperty()->SetPointSize(2.0f);
  impl_->renderer->AddActor(impl_->actor);
  impl_->voxel_mapper->SetInputData(impl_->voxels);
  impl_->voxel_mapper->SetColorModeToDirectScalars();
  impl_->voxel_mapper->SetScalarModeToUseCellData();
  impl_->voxel_actor->SetMapper(impl_->voxel_mapper);
  impl_->renderer->AddActor(impl_->voxel_actor);
  impl_->widget->installEventFilter(this);
  reset_camera();
}

SceneView::~SceneView() = default;

void SceneView::show_scan(const Scan& scan, const GridSpec& grid, const Ontology& ontology) {
  impl_->scan = scan;
  impl_->ontology = &ontology;
  impl_->ego.resize(scan.points.size());
  vtkNew<vtkPoints> points;
  points->SetNumberOfPoints(static_cast<vtkIdType>(scan.points.size()));
  vtkNew<vtkCellArray> vertices;
  for (size_t i = 0; i < scan.points.size(); ++i) {
    const auto& p = scan.points[i];
    impl_->ego[i] = (grid.sensor_to_ego * Eigen::Vector3d(p.x, p.y, p.z)).cast<float>();
    points->SetPoint(static_cast<vtkIdType>(i), impl_->ego[i].x(), impl_->ego[i].y(), impl_->ego[i].z());
    vertices->InsertNextCell(1);
    vertices->InsertCellPoint(static_cast<vtkIdType>(i));
  }
  impl_->cloud->SetPoints(points);
  impl_->cloud->SetVerts(vertices);
  rebuild_colors();
}

void SceneView::set_coloring(CloudColoring coloring) {
  coloring_ = coloring;
  rebuild_colors();
}

void SceneView::rebuild_colors() {
  const Scan& scan = impl_->scan;
  vtkNew<vtkUnsignedCharArray> colors;
  colors->SetNumberOfComponents(3);
  colors->SetNumberOfTuples(static_cast<vtkIdType>(scan.points.size()));
  float max_intensity = 1e-6f;
  for (const auto& p : scan.points) max_intensity = std::max(max_intensity, p.intensity);
  for (size_t i = 0; i < scan.points.size(); ++i) {
    unsigned char rgb[3] = {200, 200, 200};
    if (coloring_ == CloudColoring::Class && scan.labelled && impl_->ontology) {
      if (const RawClass* cls = impl_->ontology->find_raw(scan.labels[i]))
        std::copy(cls->color.begin(), cls->color.end(), rgb);
    } else if (coloring_ == CloudColoring::Intensity) {
      const auto v = static_cast<unsigned char>(40 + 215 * std::min(1.0f, scan.points[i].intensity / max_intensity));
      rgb[0] = rgb[1] = rgb[2] = v;
    } else if (coloring_ == CloudColoring::Height) {
      const float t = std::clamp((impl_->ego[i].z() + 2.0f) / 8.0f, 0.0f, 1.0f);
      rgb[0] = static_cast<unsigned char>(255 * t);
      rgb[1] = static_cast<unsigned char>(255 * (1 - std::abs(2 * t - 1)));
      rgb[2] = static_cast<unsigned char>(255 * (1 - t));
    }
    colors->SetTypedTuple(static_cast<vtkIdType>(i), rgb);
  }
  impl_->cloud->GetPointData()->SetScalars(colors);
  impl_->cloud->Modified();
  render();
}

Palette occupancy_palette(const Ontology& ontology) {
  Palette palette;
  palette.fill({128, 128, 128});
  for (const auto& cls : ontology.occupancy_classes()) palette[cls.id] = cls.color;
  return palette;
}

Palette difference_palette() {
  Palette palette;
  palette.fill({128, 128, 128});
  palette[1] = {150, 150, 150};  // same
  palette[2] = {230, 40, 40};    // missing
  palette[3] = {40, 110, 240};   // extra
  palette[4] = {245, 205, 30};   // other class
  return palette;
}

void SceneView::show_voxels(const OccupancyGrid* grid, const GridSpec& spec, const Palette& palette) {
  impl_->grid = grid;
  impl_->spec = &spec;
  impl_->palette = palette;
  rebuild_voxels();
}

void SceneView::link_camera(SceneView& other) {
  other.impl_->renderer->SetActiveCamera(impl_->renderer->GetActiveCamera());
  impl_->linked.push_back(&other);
  other.impl_->linked.push_back(this);
  other.render();
}

void SceneView::set_voxel_filter(const VoxelFilter& filter, bool rebuild) {
  filter_ = filter;
  if (rebuild) rebuild_voxels();
}

void SceneView::rebuild_voxels() {
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> quads;
  vtkNew<vtkUnsignedCharArray> colors;
  colors->SetNumberOfComponents(3);
  impl_->faces = 0;
  if (impl_->grid && impl_->spec) {
    const VoxelFaces faces = exposed_faces(*impl_->grid, *impl_->spec, filter_);
    impl_->faces = faces.face_count();
    points->SetNumberOfPoints(static_cast<vtkIdType>(faces.corners.size()));
    for (size_t c = 0; c < faces.corners.size(); ++c)
      points->SetPoint(static_cast<vtkIdType>(c), faces.corners[c].x(), faces.corners[c].y(), faces.corners[c].z());
    colors->SetNumberOfTuples(static_cast<vtkIdType>(faces.face_count()));
    for (size_t f = 0; f < faces.face_count(); ++f) {
      const vtkIdType ids[4] = {static_cast<vtkIdType>(4 * f), static_cast<vtkIdType>(4 * f + 1),
                                static_cast<vtkIdType>(4 * f + 2), static_cast<vtkIdType>(4 * f + 3)};
      quads->InsertNextCell(4, ids);
      const Rgb rgb = impl_->palette[faces.labels[f]];
      const unsigned char tuple[3] = {rgb[0], rgb[1], rgb[2]};
      colors->SetTypedTuple(static_cast<vtkIdType>(f), tuple);
    }
  }
  impl_->voxels->SetPoints(points);
  impl_->voxels->SetPolys(quads);
  impl_->voxels->GetCellData()->SetScalars(colors);
  impl_->voxels->Modified();
  render();
}

void SceneView::set_points_visible(bool visible) {
  impl_->actor->SetVisibility(visible);
  render();
}

void SceneView::set_voxels_visible(bool visible) {
  impl_->voxel_actor->SetVisibility(visible);
  render();
}

size_t SceneView::voxel_face_count() const { return impl_->faces; }

void SceneView::render() { impl_->window->Render(); }

void SceneView::render_linked() {
  for (SceneView* other : impl_->linked) {
    other->impl_->renderer->ResetCameraClippingRange();
    other->render();
  }
}

std::optional<VoxelHit> SceneView::pick(const QPoint& position) const {
  if (!impl_->grid || !impl_->spec || !impl_->voxel_actor->GetVisibility()) return std::nullopt;
  const double ratio = impl_->widget->devicePixelRatioF();
  const double x = position.x() * ratio, y = (impl_->widget->height() - 1 - position.y()) * ratio;  // VTK's y is up
  double near_point[4], far_point[4];
  vtkRenderer* r = impl_->renderer;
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
  if (watched == impl_->widget && event->type() == QEvent::MouseButtonPress) {
    impl_->press = static_cast<QMouseEvent*>(event)->pos();
  } else if (watched == impl_->widget && event->type() == QEvent::MouseMove) {
    if (static_cast<QMouseEvent*>(event)->buttons() != Qt::NoButton) QTimer::singleShot(0, this, [this] { render_linked(); });
  } else if (watched == impl_->widget && event->type() == QEvent::Wheel) {
    QTimer::singleShot(0, this, [this] { render_linked(); });
  } else if (watched == impl_->widget && event->type() == QEvent::MouseButtonRelease) {
    const auto* mouse = static_cast<QMouseEvent*>(event);
    // A click, not the end of a camera drag.
    if (mouse->button() == Qt::LeftButton && (mouse->pos() - impl_->press).manhattanLength() < 4)
      if (auto hit = pick(mouse->pos())) emit voxel_picked(hit->voxel);
  }
  return QWidget::eventFilter(watched, event);
}

void SceneView::reset_camera() {
  vtkCamera* camera = impl_->renderer->GetActiveCamera();
  camera->SetPosition(-12.0, 0.0, 9.0);
  camera->SetFocalPoint(10.0, 0.0, 0.0);
  camera->SetViewUp(0.0, 0.0, 1.0);
  camera->SetViewAngle(50.0);
  impl_->renderer->ResetCameraClippingRange();
  render();
}

size_t SceneView::point_count() const { return impl_->scan.points.size(); }

QImage SceneView::grab_frame() {
  impl_->window->Render();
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
