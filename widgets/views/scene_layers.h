#pragma once
// The 3D scene's VTK pipeline without Qt: a renderer with the scan's points
// and a grid's exposed voxel faces. The interactive SceneView and the no-X
// renderer (wildocc-render) both draw through it.
#include <array>
#include <memory>

#include "core/formats/cloud_io.h"
#include "core/grid/voxel_geometry.h"
#include "core/ontology/ontology.h"
#include "core/rellis/scan.h"

class vtkRenderer;

namespace wildocc {

// SourceScan: the aggregated cloud by the scan each point came from.
enum class CloudColoring { Class, Intensity, Height, SourceScan };

// Colour of each voxel label.
using Palette = std::array<Rgb, 256>;
Palette occupancy_palette(const Ontology& ontology);
// same grey, missing red, extra blue, other class yellow (core/metrics/grid_diff.h)
Palette difference_palette();
// right grey, missing red, unobservable violet, extra beside cyan, extra away
// blue, wrong class yellow (core/metrics/error_causes.h)
Palette error_cause_palette();
// VisibilityKind (core/grid/observed_voxels.h): occupied and observed green,
// occupied but unobserved magenta, observed free light blue.
Palette visibility_palette();

class SceneLayers {
 public:
  SceneLayers();
  ~SceneLayers();
  vtkRenderer* renderer() const;

  // `index`: the scan's place in its sequence (its colour by source scan).
  void set_scan(const Scan& scan, const GridSpec& grid, const Ontology& ontology, uint32_t index = 0);
  void set_coloring(CloudColoring coloring);
  // Nothing is kept of `grid` (a copy of its labels is): its faces are built
  // now. With spec, palette and filter as last time only the chunks of faces
  // the changed voxels touch are rebuilt (ChunkedFaces).
  void set_voxels(const OccupancyGrid* grid, const GridSpec& spec, const Palette& palette, const VoxelFilter& filter);
  // Polylines in the ego frame (the trajectory, the camera frustum), drawn as
  // one line layer; each inner vector is one polyline.
  void set_guides(const std::vector<std::vector<Eigen::Vector3f>>& polylines);
  void set_guides_visible(bool visible);
  // World-frame layers of the ground-truth pipeline's window (the aggregated
  // cloud, the meshes), placed in the scan's frame by `ego_from_world`.
  enum class WorldLayer { Aggregate, GroundMesh, NonGroundMesh, SceneMesh };
  void set_world_cloud(const PointCloud& cloud);
  void set_world_mesh(WorldLayer layer, const TriangleMesh& mesh);
  void clear_world_layers();
  void set_world_visible(WorldLayer layer, bool visible);
  void set_ego_from_world(const Eigen::Isometry3d& ego_from_world);
  void set_points_visible(bool visible);
  void set_voxels_visible(bool visible);
  // While the camera moves, a grid drawn with more than kLightFaces quads
  // (merged faces: what a frame costs) is drawn as its factor-2 coarse
  // stand-in (core/grid/grid_lod.h).
  static constexpr size_t kLightFaces = 100'000;
  // Faces are kept in chunks of kChunk³ voxels (ChunkedFaces). 8 beat 16 on a
  // dense grid: a stroke's chunks at full resolution are 7 k faces, not 31 k.
  static constexpr int kChunk = 8;
  void set_interacting(bool interacting);
  // The stand-in's faces; built when first needed after a change (the next
  // set_interacting(true) or begin_stroke), 0 before.
  size_t light_face_count() const;
  // A brush stroke: until end_stroke, a grid of more than kLightFaces faces is
  // drawn as its coarse stand-in except the chunks the stroke has changed,
  // which stay at full resolution and follow every set_voxels; so a dab's
  // frame costs about what a light grid's does. end_stroke draws the whole
  // grid at full resolution again (render after it). A light grid is drawn
  // as always.
  void begin_stroke();
  void end_stroke();
  bool stroking() const;
  // Faces drawn at full resolution during the stroke.
  size_t focus_face_count() const;
  bool voxels_visible() const;
  void reset_camera();
  size_t point_count() const;
  size_t voxel_face_count() const;  // exposed voxel faces shown
  size_t voxel_quad_count() const;  // the quads drawn for them (merged)

 private:
  void rebuild_colors();
  void rebuild_world_colors();
  void apply_voxel_visibility();
  void rebuild_voxel_geometry();
  void refresh_coarse();
  void leave_out_of_stand_in(const std::vector<size_t>& chunks);
  void rebuild_focus();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace wildocc
