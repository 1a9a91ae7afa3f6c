#pragma once
// Stage 5: a world-frame mesh into a scan's grid. Faces are rasterized
// exactly (triangle–box overlap); SurroundOcc's vertex binning is kept for
// parity (MEASURED.md: it misses 22–33 % of the voxels at depth 8).
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <vector>

#include "core/formats/cloud_io.h"
#include "core/grid/grid_spec.h"
#include "core/pipeline/gt_config.h"

namespace wildocc {

// Faces bucketed by the 4 m xy tile of their centroid, so a scan touches only
// the faces near its grid.
class MeshIndex {
 public:
  explicit MeshIndex(const TriangleMesh& mesh);
  const TriangleMesh& mesh() const { return mesh_; }
  // Faces whose centroid lies in the xy box grown by the largest face extent.
  std::vector<uint32_t> faces_in(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) const;

 private:
  TriangleMesh mesh_;
  double tile_ = 4.0, max_extent_ = 0;
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
  int nx_ = 0, ny_ = 0;
  std::vector<std::vector<uint32_t>> tiles_;
};

// Points bucketed by the 4 m xy tile they lie in, so a scan touches only the
// points near its grid.
class PointTileIndex {
 public:
  explicit PointTileIndex(const std::vector<Eigen::Vector3f>& world_points);
  size_t size() const { return points_.size(); }
  // Sets occupied[v] = 1 for every voxel holding one of the points.
  void mark_voxels(const Eigen::Isometry3d& ego_from_world, const GridSpec& grid, std::vector<uint8_t>& occupied) const;

 private:
  double tile_ = 4.0;
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
  int nx_ = 0, ny_ = 0;
  std::vector<Eigen::Vector3f> points_;  // sorted by tile
  std::vector<size_t> tile_begin_;       // nx·ny + 1 offsets into points_
};

// Exact overlap of a triangle with the half-open axis-aligned box
// [centre - half, centre + half) (separating axes: box normals, triangle
// normal, 9 edge cross products). A triangle that only touches the box's
// upper faces, edges or corners misses it: those points are the next
// voxel's (SPEC §2), as GridSpec::voxel_of says for a point.
bool triangle_overlaps_box(const Eigen::Vector3d& centre, const Eigen::Vector3d& half, const Eigen::Vector3d& a,
                           const Eigen::Vector3d& b, const Eigen::Vector3d& c);

// Sets occupied[v] = 1 for every voxel the mesh touches (faces) or holds a
// vertex of (vertices). `ego_from_world` maps the mesh into the grid's frame.
// Faces are tested in voxel units, (p - min) / s as voxel_of computes them,
// so a face lying in a boundary plane marks the voxels its points are in.
void voxelize_mesh(const MeshIndex& index, const Eigen::Isometry3d& ego_from_world, const GridSpec& grid,
                   VoxelizeMode mode, std::vector<uint8_t>& occupied);

// World-frame xy box of a grid placed by ego_from_world.
std::pair<Eigen::Vector2d, Eigen::Vector2d> grid_footprint(const Eigen::Isometry3d& ego_from_world, const GridSpec& grid);

}  // namespace wildocc
