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

#include <QColor>
#include <cmath>

#include <algorithm>

#include "core/grid/grid_lod.h"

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
  vtkNew<vtkPolyData> coarse_voxels;  // the lighter stand-in while the camera moves
  vtkNew<vtkPolyDataMapper> coarse_mapper;
  vtkNew<vtkActor> coarse_actor;
  size_t coarse_faces = 0;
  bool interacting = false, voxels_on = true;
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
  uint32_t scan_index = 0;
  PointCloud world_cloud;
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
  impl_->coarse_mapper->SetInputData(impl_->coarse_voxels);
  impl_->coarse_mapper->SetColorModeToDirectScalars();
  impl_->coarse_mapper->SetScalarModeToUseCellData();
  impl_->coarse_actor->SetMapper(impl_->coarse_mapper);
  impl_->coarse_actor->SetVisibility(false);
  impl_->renderer->AddActor(impl_->coarse_actor);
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
  points->SetNumberOfPoints(static_cast<vtkIdType>(cloud.size()));
  vtkNew<vtkCellArray> vertices;
  for (size_t i = 0; i < cloud.size(); ++i) {
    const auto& p = cloud.positions[i];
    points->SetPoint(static_cast<vtkIdType>(i), p[0], p[1], p[2]);
    vertices->InsertNextCell(1);
    vertices->InsertCellPoint(static_cast<vtkIdType>(i));
  }
  impl_->world_cloud = cloud;
  auto& w = impl_->world[0];
  w.data->SetPoints(points);
  w.data->SetVerts(vertices);
  rebuild_world_colors();
}

namespace {
// Blue (low) → green → red (high).
void ramp(float t, unsigned char rgb[3]) {
  t = std::clamp(t, 0.0f, 1.0f);
  rgb[0] = static_cast<unsigned char>(255 * t);
  rgb[1] = static_cast<unsigned char>(255 * (1 - std::abs(2 * t - 1)));
  rgb[2] = static_cast<unsigned char>(255 * (1 - t));
}

// Neighbouring scans get clearly different hues (golden-angle steps).
void scan_color(uint32_t scan, unsigned char rgb[3]) {
  const QColor c = QColor::fromHsvF(std::fmod(scan * 0.381966, 1.0), 0.75, 0.95);
  rgb[0] = static_cast<unsigned char>(c.red());
  rgb[1] = static_cast<unsigned char>(c.green());
  rgb[2] = static_cast<unsigned char>(c.blue());
}
}  // namespace

void SceneLayers::rebuild_world_colors() {
  const PointCloud& cloud = impl_->world_cloud;
  vtkNew<vtkUnsignedCharArray> colors;
  colors->SetNumberOfComponents(3);
  colors->SetNumberOfTuples(static_cast<vtkIdType>(cloud.size()));
  float max_intensity = 1e-6f, z_lo = 1e30f, z_hi = -1e30f;
  for (float v : cloud.intensity) max_intensity = std::max(max_intensity, v);
  for (const auto& p : cloud.positions) {
    z_lo = std::min(z_lo, p[2]);
    z_hi = std::max(z_hi, p[2]);
  }
  for (size_t i = 0; i < cloud.size(); ++i) {
    unsigned char rgb[3] = {230, 230, 230};
    switch (impl_->coloring) {
      case CloudColoring::Class:
        if (!cloud.colors.empty()) std::copy(cloud.colors[i].begin(), cloud.colors[i].end(), rgb);
        break;
      case CloudColoring::Intensity:
        if (!cloud.intensity.empty()) rgb[0] = rgb[1] = rgb[2] = static_cast<unsigned char>(40 + 215 * std::min(1.0f, cloud.intensity[i] / max_intensity));
        break;
      case CloudColoring::Height: ramp((cloud.positions[i][2] - z_lo) / std::max(1e-3f, z_hi - z_lo), rgb); break;
      case CloudColoring::SourceScan:
        if (!cloud.source_scan.empty()) scan_color(cloud.source_scan[i], rgb);
        break;
    }
    colors->SetTypedTuple(static_cast<vtkIdType>(i), rgb);
  }
  auto& w = impl_->world[0];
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
  impl_->world_cloud = {};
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

void SceneLayers::set_scan(const Scan& scan, const GridSpec& grid, const Ontology& ontology, uint32_t index) {
  impl_->scan = scan;
  impl_->scan_index = index;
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
  rebuild_world_colors();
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
      ramp((impl_->ego[i].z() + 2.0f) / 8.0f, rgb);
    } else if (impl_->coloring == CloudColoring::SourceScan) {
      scan_color(impl_->scan_index, rgb);
    }
    colors->SetTypedTuple(static_cast<vtkIdType>(i), rgb);
  }
  impl_->cloud->GetPointData()->SetScalars(colors);
  impl_->cloud->Modified();
}

namespace {
// One quad per exposed face, coloured by its voxel's label.
size_t fill_faces(vtkPolyData* data, const OccupancyGrid* grid, const GridSpec& spec, const Palette& palette,
                  const VoxelFilter& filter) {
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> quads;
  vtkNew<vtkUnsignedCharArray> colors;
  colors->SetNumberOfComponents(3);
  size_t count = 0;
  if (grid) {
    const VoxelFaces faces = exposed_faces(*grid, spec, filter);
    count = faces.face_count();
    points->SetNumberOfPoints(static_cast<vtkIdType>(faces.corners.size()));
    for (size_t c = 0; c < faces.corners.size(); ++c)
      points->SetPoint(static_cast<vtkIdType>(c), faces.corners[c].x(), faces.corners[c].y(), faces.corners[c].z());
    colors->SetNumberOfTuples(static_cast<vtkIdType>(count));
    for (size_t f = 0; f < count; ++f) {
      const vtkIdType ids[4] = {static_cast<vtkIdType>(4 * f), static_cast<vtkIdType>(4 * f + 1),
                                static_cast<vtkIdType>(4 * f + 2), static_cast<vtkIdType>(4 * f + 3)};
      quads->InsertNextCell(4, ids);
      const Rgb rgb = palette[faces.labels[f]];
      const unsigned char tuple[3] = {rgb[0], rgb[1], rgb[2]};
      colors->SetTypedTuple(static_cast<vtkIdType>(f), tuple);
    }
  }
  data->SetPoints(points);
  data->SetPolys(quads);
  data->GetCellData()->SetScalars(colors);
  data->Modified();
  return count;
}
}  // namespace

void SceneLayers::set_voxels(const OccupancyGrid* grid, const GridSpec& spec, const Palette& palette,
                             const VoxelFilter& filter) {
  impl_->faces = fill_faces(impl_->voxels, grid, spec, palette, filter);
  impl_->coarse_faces = 0;
  if (grid && impl_->faces > kLightFaces) {
    const CoarseGrid coarse = coarsen(*grid, spec, filter, 2);
    impl_->coarse_faces = fill_faces(impl_->coarse_voxels, &coarse.grid, coarse.spec, palette, VoxelFilter{});
  } else {
    fill_faces(impl_->coarse_voxels, nullptr, spec, palette, filter);
  }
  apply_voxel_visibility();
}

void SceneLayers::set_interacting(bool interacting) {
  impl_->interacting = interacting;
  apply_voxel_visibility();
}

void SceneLayers::apply_voxel_visibility() {
  const bool light = impl_->interacting && impl_->coarse_faces > 0;
  impl_->voxel_actor->SetVisibility(impl_->voxels_on && !light);
  impl_->coarse_actor->SetVisibility(impl_->voxels_on && light);
}

void SceneLayers::set_points_visible(bool visible) { impl_->actor->SetVisibility(visible); }
void SceneLayers::set_voxels_visible(bool visible) {
  impl_->voxels_on = visible;
  apply_voxel_visibility();
}
bool SceneLayers::voxels_visible() const { return impl_->voxels_on; }
size_t SceneLayers::point_count() const { return impl_->scan.points.size(); }
size_t SceneLayers::voxel_face_count() const { return impl_->faces; }
size_t SceneLayers::light_face_count() const { return impl_->coarse_faces; }

void SceneLayers::reset_camera() {
  vtkCamera* camera = impl_->renderer->GetActiveCamera();
  camera->SetPosition(-12.0, 0.0, 9.0);
  camera->SetFocalPoint(10.0, 0.0, 0.0);
  camera->SetViewUp(0.0, 0.0, 1.0);
  camera->SetViewAngle(50.0);
  impl_->renderer->ResetCameraClippingRange();
}

}  // namespace wildocc
