#include "widgets/views/scene_layers.h"

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkFloatArray.h>
#include <vtkIdTypeArray.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkUnsignedCharArray.h>

#include <QColor>
#include <cmath>

#include <algorithm>
#include <utility>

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

Palette visibility_palette() {
  Palette palette;
  palette.fill({128, 128, 128});
  palette[1] = {70, 170, 90};    // occupied, observed
  palette[2] = {215, 50, 200};   // occupied, unobserved
  palette[3] = {160, 210, 245};  // observed free
  return palette;
}

Palette error_cause_palette() {
  Palette palette;
  palette.fill({128, 128, 128});
  palette[1] = {230, 40, 40};    // missing
  palette[2] = {170, 90, 220};   // unobservable
  palette[3] = {40, 210, 220};   // extra beside a truth surface
  palette[4] = {40, 80, 240};    // extra away from any
  palette[5] = {245, 205, 30};   // wrong class
  palette[6] = {150, 150, 150};  // right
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
  vtkNew<vtkPolyData> coarse_voxels;  // the lighter stand-in while the camera moves or a stroke paints
  vtkNew<vtkPolyDataMapper> coarse_mapper;
  vtkNew<vtkActor> coarse_actor;
  vtkNew<vtkPolyData> focus_voxels;  // a stroke's chunks at full resolution, over the stand-in
  vtkNew<vtkPolyDataMapper> focus_mapper;
  vtkNew<vtkActor> focus_actor;
  size_t coarse_faces = 0, focus_faces = 0;
  bool interacting = false, voxels_on = true, stroking = false;
  // The faces by chunk; the polydata above are filled from them when drawn.
  // Merged into rectangles (greedy meshing): fewer quads for llvmpipe to
  // transform and set up; a flat ground of 8×8 voxel faces is one quad.
  ChunkedFaces fine{kChunk, FaceMerging::Greedy};
  ChunkedFaces coarse{kChunk / 2, FaceMerging::Greedy};  // of the factor-2 stand-in: its chunk c covers fine chunk c
  Palette palette{};
  std::vector<uint8_t> focus;  // per fine chunk: changed by the current stroke
  bool fine_stale = false, coarse_stale = true;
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
  size_t faces = 0, quads = 0;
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
  impl_->voxel_mapper->SetScalarModeToUsePointData();
  impl_->voxel_actor->SetMapper(impl_->voxel_mapper);
  // Exposed faces close every shown region (a hidden or outside neighbour
  // exposes its face), so culling back faces drops nothing visible; it halved
  // the random 200 k-voxel grid's frame under llvmpipe (612 → 361 ms).
  impl_->voxel_actor->GetProperty()->BackfaceCullingOn();
  impl_->renderer->AddActor(impl_->voxel_actor);
  impl_->coarse_mapper->SetInputData(impl_->coarse_voxels);
  impl_->coarse_mapper->SetColorModeToDirectScalars();
  impl_->coarse_mapper->SetScalarModeToUsePointData();
  impl_->coarse_actor->SetMapper(impl_->coarse_mapper);
  impl_->coarse_actor->SetVisibility(false);
  impl_->renderer->AddActor(impl_->coarse_actor);
  impl_->focus_mapper->SetInputData(impl_->focus_voxels);
  impl_->focus_mapper->SetColorModeToDirectScalars();
  impl_->focus_mapper->SetScalarModeToUsePointData();
  impl_->focus_actor->SetMapper(impl_->focus_mapper);
  impl_->focus_actor->SetVisibility(false);
  impl_->focus_actor->GetProperty()->BackfaceCullingOn();
  impl_->coarse_actor->GetProperty()->BackfaceCullingOn();
  impl_->renderer->AddActor(impl_->focus_actor);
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
// One quad per face of the listed chunks, coloured by its voxel's label.
// The arrays are written in place, not cell by cell. The colour is on the
// quad's four corners, not on the cell: with cell colours VTK's fragment
// shader fetches each fragment's colour from a texture buffer by primitive id,
// which under llvmpipe cost the random half-full grid 180-181 ms a frame
// against 145-154 ms (bench_render, three runs each; the same picture: the
// four corners hold the same colour).
size_t fill_faces(vtkPolyData* data, const ChunkedFaces& faces, const std::vector<size_t>& chunks,
                  const Palette& palette) {
  size_t count = 0;
  for (size_t c : chunks) count += faces.chunk(c).face_count();
  vtkNew<vtkFloatArray> xyz;
  xyz->SetNumberOfComponents(3);
  xyz->SetNumberOfTuples(static_cast<vtkIdType>(4 * count));
  vtkNew<vtkIdTypeArray> offsets, connectivity;
  offsets->SetNumberOfValues(static_cast<vtkIdType>(count + 1));
  connectivity->SetNumberOfValues(static_cast<vtkIdType>(4 * count));
  vtkNew<vtkUnsignedCharArray> colors;
  colors->SetNumberOfComponents(3);
  colors->SetNumberOfTuples(static_cast<vtkIdType>(4 * count));
  float* p = xyz->GetPointer(0);
  unsigned char* rgb = colors->GetPointer(0);
  vtkIdType f = 0;
  for (size_t c : chunks) {
    const VoxelFaces& chunk = faces.chunk(c);
    for (const Eigen::Vector3f& corner : chunk.corners) p = std::copy(corner.data(), corner.data() + 3, p);
    for (uint8_t label : chunk.labels) {
      offsets->SetValue(f, 4 * f);
      for (vtkIdType n = 0; n < 4; ++n) connectivity->SetValue(4 * f + n, 4 * f + n);
      for (int corner = 0; corner < 4; ++corner)
        rgb = std::copy(palette[label].begin(), palette[label].end(), rgb);
      ++f;
    }
  }
  offsets->SetValue(f, 4 * f);
  vtkNew<vtkPoints> points;
  points->SetData(xyz);
  vtkNew<vtkCellArray> quads;
  quads->SetData(offsets, connectivity);
  data->SetPoints(points);
  data->SetPolys(quads);
  data->GetPointData()->SetScalars(colors);
  data->Modified();
  return count;
}

std::vector<size_t> all_chunks(const ChunkedFaces& faces) {
  std::vector<size_t> out(faces.chunk_count());
  for (size_t c = 0; c < out.size(); ++c) out[c] = c;
  return out;
}

// Faces depend on the grid's geometry, not on its sensor pose.
bool same_geometry(const GridSpec& a, const GridSpec& b) {
  return a.min == b.min && a.voxel_size == b.voxel_size && a.dims == b.dims;
}
}  // namespace

void SceneLayers::set_voxels(const OccupancyGrid* grid, const GridSpec& spec, const Palette& palette,
                             const VoxelFilter& filter) {
  Impl& m = *impl_;
  const bool same = grid && !m.fine.empty() && same_geometry(spec, m.fine.spec()) && palette == m.palette &&
                    filter == m.fine.filter() && grid->dims() == m.fine.grid().dims();
  m.palette = palette;
  if (!same) {
    // Another grid geometry, colours or filter: every face may differ.
    if (grid)
      m.fine.reset(*grid, spec, filter);
    else
      m.fine.clear();
    m.coarse.clear();
    m.coarse_faces = 0;
    m.focus.assign(m.fine.chunk_count(), 0);
    rebuild_focus();
    m.coarse_stale = m.fine_stale = true;
  } else {
    const ChunkedFaces::Update update = m.fine.update(*grid);
    if (!update.rebuilt.empty()) {
      m.fine_stale = true;
      if (m.stroking) {
        // The stroke's chunks change, the stand-in's others do not: it only
        // has to leave out the chunks new to the stroke.
        std::vector<size_t> added;
        for (size_t c : update.changed)
          if (!std::exchange(m.focus[c], uint8_t(1))) added.push_back(c);
        if (!added.empty()) leave_out_of_stand_in(added);
        rebuild_focus();
      } else {
        m.coarse_stale = true;
      }
    }
  }
  m.faces = m.fine.voxel_face_count();
  m.quads = m.fine.face_count();
  apply_voxel_visibility();
}

void SceneLayers::rebuild_focus() {
  Impl& m = *impl_;
  std::vector<size_t> chunks;
  for (size_t c = 0; c < m.focus.size(); ++c)
    if (m.focus[c]) chunks.push_back(c);
  fill_faces(m.focus_voxels, m.fine, chunks, m.palette);
  m.focus_faces = 0;
  for (size_t c : chunks) m.focus_faces += m.fine.chunk(c).voxel_faces;
}

namespace {
// Empties the stand-in's blocks over the given fine chunks (a factor-2 block
// lies in one chunk: chunks have an even size).
void clear_blocks(OccupancyGrid& stand_in, const ChunkedFaces& fine, const std::vector<size_t>& chunks) {
  for (size_t c : chunks) {
    const auto [lo, hi] = fine.chunk_box(c);
    for (int i = lo[0] / 2; i < (hi[0] + 1) / 2; ++i)
      for (int j = lo[1] / 2; j < (hi[1] + 1) / 2; ++j)
        for (int k = lo[2] / 2; k < (hi[2] + 1) / 2; ++k) stand_in.set(i, j, k, kEmpty);
  }
}
}  // namespace

void SceneLayers::refresh_coarse() {
  Impl& m = *impl_;
  m.coarse_stale = false;
  CoarseGrid stand_in = coarsen(m.fine.grid(), m.fine.spec(), m.fine.filter(), 2);
  // A stroke's chunks are drawn at full resolution: left out here, so the
  // stand-in's faces toward them are exposed.
  std::vector<size_t> focus;
  for (size_t c = 0; c < m.focus.size(); ++c)
    if (m.focus[c]) focus.push_back(c);
  clear_blocks(stand_in.grid, m.fine, focus);
  if (m.coarse.empty())
    m.coarse.reset(stand_in.grid, stand_in.spec, VoxelFilter{});
  else
    m.coarse.update(stand_in.grid);
  fill_faces(m.coarse_voxels, m.coarse, all_chunks(m.coarse), m.palette);
  m.coarse_faces = m.coarse.voxel_face_count();
}

void SceneLayers::leave_out_of_stand_in(const std::vector<size_t>& chunks) {
  Impl& m = *impl_;
  if (m.coarse_stale || m.coarse.empty()) return;  // refresh_coarse leaves out every stroke chunk
  OccupancyGrid stand_in = m.coarse.grid();
  clear_blocks(stand_in, m.fine, chunks);
  m.coarse.update(stand_in);
  fill_faces(m.coarse_voxels, m.coarse, all_chunks(m.coarse), m.palette);
  m.coarse_faces = m.coarse.voxel_face_count();
}

void SceneLayers::set_interacting(bool interacting) {
  impl_->interacting = interacting;
  apply_voxel_visibility();
}

void SceneLayers::begin_stroke() {
  Impl& m = *impl_;
  m.stroking = true;
  std::fill(m.focus.begin(), m.focus.end(), 0);
  rebuild_focus();
  apply_voxel_visibility();
}

void SceneLayers::end_stroke() {
  Impl& m = *impl_;
  if (!m.stroking) return;
  m.stroking = false;
  if (std::find(m.focus.begin(), m.focus.end(), 1) != m.focus.end())
    m.coarse_stale = true;  // the left-out chunks return
  std::fill(m.focus.begin(), m.focus.end(), 0);
  rebuild_focus();
  apply_voxel_visibility();
}

bool SceneLayers::stroking() const {
  return impl_->stroking;
}
size_t SceneLayers::focus_face_count() const {
  return impl_->focus_faces;
}

// Builds what is about to be drawn and only that: the stand-in is not
// rebuilt while a full-resolution grid is shown, nor the full grid during a
// heavy grid's stroke.
void SceneLayers::apply_voxel_visibility() {
  Impl& m = *impl_;
  const bool light = m.fine.face_count() > kLightFaces && (m.interacting || m.stroking);
  if (light && m.coarse_stale) refresh_coarse();
  if (!light && m.fine_stale) {
    fill_faces(m.voxels, m.fine, all_chunks(m.fine), m.palette);
    m.fine_stale = false;
  }
  m.voxel_actor->SetVisibility(m.voxels_on && !light);
  m.coarse_actor->SetVisibility(m.voxels_on && light);
  m.focus_actor->SetVisibility(m.voxels_on && light && m.stroking);
}

void SceneLayers::set_points_visible(bool visible) { impl_->actor->SetVisibility(visible); }
void SceneLayers::set_voxels_visible(bool visible) {
  impl_->voxels_on = visible;
  apply_voxel_visibility();
}
bool SceneLayers::voxels_visible() const { return impl_->voxels_on; }
size_t SceneLayers::point_count() const { return impl_->scan.points.size(); }
size_t SceneLayers::voxel_face_count() const { return impl_->faces; }
size_t SceneLayers::voxel_quad_count() const { return impl_->quads; }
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
