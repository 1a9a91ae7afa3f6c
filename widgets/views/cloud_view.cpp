#include "widgets/views/cloud_view.h"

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

#include <QImage>
#include <QVBoxLayout>
#include <algorithm>

#include "core/grid/grid_spec.h"
#include "core/ontology/ontology.h"

namespace wildocc {

struct CloudView::Impl {
  QVTKOpenGLNativeWidget* widget = nullptr;
  vtkNew<vtkGenericOpenGLRenderWindow> window;
  vtkNew<vtkRenderer> renderer;
  vtkNew<vtkPolyData> cloud;
  vtkNew<vtkPolyDataMapper> mapper;
  vtkNew<vtkActor> actor;
  Scan scan;
  std::vector<Eigen::Vector3f> ego;
  const Ontology* ontology = nullptr;
};

CloudView::CloudView(QWidget* parent) : QWidget(parent), impl_(std::make_unique<Impl>()) {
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
  reset_camera();
}

CloudView::~CloudView() = default;

void CloudView::show_scan(const Scan& scan, const GridSpec& grid, const Ontology& ontology) {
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

void CloudView::set_coloring(CloudColoring coloring) {
  coloring_ = coloring;
  rebuild_colors();
}

void CloudView::rebuild_colors() {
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
  impl_->window->Render();
}

void CloudView::reset_camera() {
  vtkCamera* camera = impl_->renderer->GetActiveCamera();
  camera->SetPosition(-12.0, 0.0, 9.0);
  camera->SetFocalPoint(10.0, 0.0, 0.0);
  camera->SetViewUp(0.0, 0.0, 1.0);
  camera->SetViewAngle(50.0);
  impl_->renderer->ResetCameraClippingRange();
  impl_->window->Render();
}

size_t CloudView::point_count() const { return impl_->scan.points.size(); }

QImage CloudView::grab_frame() {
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
