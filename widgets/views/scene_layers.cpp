#include "widgets/views/scene_layers.h"

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkMatrix4x4.h>

#include <algorithm>

namespace wildocc {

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

struct SceneLayers::Impl {
  vtkNew<vtkRenderer> renderer;
  vtkNew<vtkPolyData> cloud;
  vtkNew<vtkPolyDataMapper> mapper;
  vtkNew<vtkActor> actor;
  vtkNew<vtkPolyData> voxels;
  vtkNew<vtkPolyDataMapper> voxel_mapper;
  vtkNew<vtkActor> voxel_actor;
  vtkNew<vtkPolyData> guides;
  vtkNew<vtkPolyDataMapper> guide_mapper;
  vtkNew<vtkActor> guide_actor;
  struct World {
    vtkNew<vtkPolyData> data;
    vtkNew<vtkPolyDataMapper> mapper;
    vtkNew<vtkActor> actor;
  };
  std::array<World, 4> world;
  Scan scan;
  std::vector<Eigen::Vector3f> ego;
  const Ontology* ontology = nullptr;
  CloudColoring coloring = CloudColoring::Class;
  size_t faces = 0;
};

SceneLayers::SceneLayers() : impl_(std::make_unique<Impl>()) {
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
  impl_->guide_mapper->SetInputData(impl_->guides);
  impl_->guide_actor->SetMapper(impl_->guide_mapper);
  impl_->guide_actor->GetProperty()->SetColor(1.0, 0.85, 0.2);
  impl_->guide_actor->GetProperty()->SetLineWidth(2.0f);
  impl_->renderer->AddActor(impl_->guide_actor);
  double mesh_colors[4][3] = {{1, 1, 1}, {0.62, 0.45, 0.28}, {0.35, 0.75, 0.35}, {0.7, 0.7, 0.75}};
  for (size_t l = 0; l < impl_->world.size(); ++l) {
    auto& w = impl_->world[l];
    w.mapper->SetInputData(w.data);
    w.actor->SetMapper(w.mapper);
    w.actor->GetProperty()->SetColor(mesh_colors[l]);
    w.actor->SetVisibility(false);
    impl_->renderer->AddActor(w.actor);
  }
  impl_->world[0].mapper->SetColorModeToDirectScalars();
  impl_->world[0].actor->GetProperty()->SetPointSize(1.5f);
  reset_camera();
}

void SceneLayers::set_world_cloud(const PointCloud& cloud) {
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> vertices;
  vtkNew<vtkUnsignedCharArray> colors;
  colors->SetNumberOfComponents(3);
  for (size_t i = 0; i < cloud.size(); ++i) {
    const auto& p = cloud.positions[i];
    vertices->InsertNextCell(1);
    vertices->InsertCellPoint(points->InsertNextPoint(p[0], p[1], p[2]));
    const Rgb c = cloud.colors.empty() ? Rgb{230, 230, 230} : cloud.colors[i];
    const unsigned char rgb[3] = {c[0], c[1], c[2]};
    colors->InsertNextTypedTuple(rgb);
  }
  auto& w = impl_->world[0];
  w.data->SetPoints(points);
  w.data->SetVerts(vertices);
  w.data->GetPointData()->SetScalars(colors);
  w.data->Modified();
}

void SceneLayers::set_world_mesh(WorldLayer layer, const TriangleMesh& mesh) {
  vtkNew<vtkPoints> points;
  points->SetNumberOfPoints(static_cast<vtkIdType>(mesh.vertices.size()));
  for (size_t v = 0; v < mesh.vertices.size(); ++v)
    points->SetPoint(static_cast<vtkIdType>(v), mesh.vertices[v][0], mesh.vertices[v][1], mesh.vertices[v][2]);
  vtkNew<vtkCellArray> triangles;
  for (const auto& f : mesh.faces) {
    const vtkIdType ids[3] = {f[0], f[1], f[2]};
    triangles->InsertNextCell(3, ids);
  }
  auto& w = impl_->world[static_cast<size_t>(layer)];
  w.data->SetPoints(points);
  w.data->SetPolys(triangles);
  w.data->Modified();
}

void SceneLayers::clear_world_layers() {
  for (auto& w : impl_->world) {
    w.data->Initialize();
    w.data->Modified();
  }
}

void SceneLayers::set_world_visible(WorldLayer layer, bool visible) {
  impl_->world[static_cast<size_t>(layer)].actor->SetVisibility(visible);
}

void SceneLayers::set_ego_from_world(const Eigen::Isometry3d& ego_from_world) {
  vtkNew<vtkMatrix4x4> m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m->SetElement(r, c, ego_from_world.matrix()(r, c));
  for (auto& w : impl_->world) w.actor->SetUserMatrix(m);
}

void SceneLayers::set_guides(const std::vector<std::vector<Eigen::Vector3f>>& polylines) {
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> lines;
  for (const auto& line : polylines) {
    if (line.size() < 2) continue;
    lines->InsertNextCell(static_cast<vtkIdType>(line.size()));
    for (const auto& p : line) lines->InsertCellPoint(points->InsertNextPoint(p.x(), p.y(), p.z()));
  }
  impl_->guides->SetPoints(points);
  impl_->guides->SetLines(lines);
  impl_->guides->Modified();
}

void SceneLayers::set_guides_visible(bool visible) { impl_->guide_actor->SetVisibility(visible); }

SceneLayers::~SceneLayers() = default;

vtkRenderer* SceneLayers::renderer() const { return impl_->renderer; }

void SceneLayers::set_scan(const Scan& scan, const GridSpec& grid, const Ontology& ontology) {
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

void SceneLayers::set_coloring(CloudColoring coloring) {
  impl_->coloring = coloring;
  rebuild_colors();
}

void SceneLayers::rebuild_colors() {
  const Scan& scan = impl_->scan;
  vtkNew<vtkUnsignedCharArray> colors;
  colors->SetNumberOfComponents(3);
  colors->SetNumberOfTuples(static_cast<vtkIdType>(scan.points.size()));
  float max_intensity = 1e-6f;
  for (const auto& p : scan.points) max_intensity = std::max(max_intensity, p.intensity);
  for (size_t i = 0; i < scan.points.size(); ++i) {
    unsigned char rgb[3] = {200, 200, 200};
    if (impl_->coloring == CloudColoring::Class && scan.labelled && impl_->ontology) {
      if (const RawClass* cls = impl_->ontology->find_raw(scan.labels[i])) std::copy(cls->color.begin(), cls->color.end(), rgb);
    } else if (impl_->coloring == CloudColoring::Intensity) {
      const auto v = static_cast<unsigned char>(40 + 215 * std::min(1.0f, scan.points[i].intensity / max_intensity));
      rgb[0] = rgb[1] = rgb[2] = v;
    } else if (impl_->coloring == CloudColoring::Height) {
      const float t = std::clamp((impl_->ego[i].z() + 2.0f) / 8.0f, 0.0f, 1.0f);
      rgb[0] = static_cast<unsigned char>(255 * t);
      rgb[1] = static_cast<unsigned char>(255 * (1 - std::abs(2 * t - 1)));
      rgb[2] = static_cast<unsigned char>(255 * (1 - t));
    }
    colors->SetTypedTuple(static_cast<vtkIdType>(i), rgb);
  }
  impl_->cloud->GetPointData()->SetScalars(colors);
  impl_->cloud->Modified();
}

void SceneLayers::set_voxels(const OccupancyGrid* grid, const GridSpec& spec, const Palette& palette,
                             const VoxelFilter& filter) {
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> quads;
  vtkNew<vtkUnsignedCharArray> colors;
  colors->SetNumberOfComponents(3);
  impl_->faces = 0;
  if (grid) {
    const VoxelFaces faces = exposed_faces(*grid, spec, filter);
    impl_->faces = faces.face_count();
    points->SetNumberOfPoints(static_cast<vtkIdType>(faces.corners.size()));
    for (size_t c = 0; c < faces.corners.size(); ++c)
      points->SetPoint(static_cast<vtkIdType>(c), faces.corners[c].x(), faces.corners[c].y(), faces.corners[c].z());
    colors->SetNumberOfTuples(static_cast<vtkIdType>(faces.face_count()));
    for (size_t f = 0; f < faces.face_count(); ++f) {
      const vtkIdType ids[4] = {static_cast<vtkIdType>(4 * f), static_cast<vtkIdType>(4 * f + 1),
                                static_cast<vtkIdType>(4 * f + 2), static_cast<vtkIdType>(4 * f + 3)};
      quads->InsertNextCell(4, ids);
      const Rgb rgb = palette[faces.labels[f]];
      const unsigned char tuple[3] = {rgb[0], rgb[1], rgb[2]};
      colors->SetTypedTuple(static_cast<vtkIdType>(f), tuple);
    }
  }
  impl_->voxels->SetPoints(points);
  impl_->voxels->SetPolys(quads);
  impl_->voxels->GetCellData()->SetScalars(colors);
  impl_->voxels->Modified();
}

void SceneLayers::set_points_visible(bool visible) { impl_->actor->SetVisibility(visible); }
void SceneLayers::set_voxels_visible(bool visible) { impl_->voxel_actor->SetVisibility(visible); }
bool SceneLayers::voxels_visible() const { return impl_->voxel_actor->GetVisibility() != 0; }
size_t SceneLayers::point_count() const { return impl_->scan.points.size(); }
size_t SceneLayers::voxel_face_count() const { return impl_->faces; }

void SceneLayers::reset_camera() {
  vtkCamera* camera = impl_->renderer->GetActiveCamera();
  camera->SetPosition(-12.0, 0.0, 9.0);
  camera->SetFocalPoint(10.0, 0.0, 0.0);
  camera->SetViewUp(0.0, 0.0, 1.0);
  camera->SetViewAngle(50.0);
  impl_->renderer->ResetCameraClippingRange();
}

}  // namespace wildocc
