#pragma once
// Geometry of a grid for views and picking, kept in core so it is testable
// without a GPU: the exposed faces of the occupied voxels (one quad per face
// between an occupied voxel and a hidden or empty neighbour), and the first
// visible occupied voxel along a ray (3D DDA, Amanatides & Woo).
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "core/grid/grid_spec.h"
#include "core/grid/occupancy_grid.h"

namespace wildocc {

// Which voxels are drawn: by label (0 empty and 255 ignore never are), a
// z-slice, and a clipping box of voxel indices (inclusive on both ends).
struct VoxelFilter {
  std::array<bool, 256> visible{};
  int k_max = 1 << 30;  // z-slice: voxels with k > k_max are hidden
  VoxelIndex box_min{0, 0, 0};
  VoxelIndex box_max{1 << 30, 1 << 30, 1 << 30};
  VoxelFilter() {
    visible.fill(true);
    visible[0] = visible[255] = false;
  }
  bool in_box(int i, int j, int k) const {
    return i >= box_min[0] && j >= box_min[1] && k >= box_min[2] && i <= box_max[0] && j <= box_max[1] &&
           k <= box_max[2] && k <= k_max;
  }
  bool shows(uint8_t label, int i, int j, int k) const { return visible[label] && in_box(i, j, k); }
  bool operator==(const VoxelFilter& other) const = default;
  bool clips() const { return box_min != VoxelIndex{0, 0, 0} || box_max[0] < (1 << 30) || box_max[1] < (1 << 30) || box_max[2] < (1 << 30); }
};

// Quads: one per exposed voxel face, or (merged_faces) rectangles of them.
struct VoxelFaces {
  std::vector<Eigen::Vector3f> corners;  // 4 per quad, counter-clockwise seen from outside (ego frame)
  std::vector<uint8_t> labels;           // one per quad
  std::vector<uint32_t> voxels;          // linear index of the voxel at each quad's first corner
  size_t voxel_faces = 0;                // exposed voxel faces the quads cover
  size_t face_count() const { return labels.size(); }
};

VoxelFaces exposed_faces(const OccupancyGrid& grid, const GridSpec& spec, const VoxelFilter& filter);
// The faces of the voxels in [lo, hi) only (neighbours outside the box still
// hide faces): the same faces, in the same order, as the whole-grid call
// gives for those voxels.
VoxelFaces exposed_faces(const OccupancyGrid& grid, const GridSpec& spec, const VoxelFilter& filter,
                         const VoxelIndex& lo, const VoxelIndex& hi);

// The same exposed faces merged into as few quads as a greedy sweep finds:
// per direction and slice, rectangles of faces of one label (greedy meshing).
// They cover exactly the faces of exposed_faces for the voxels in [lo, hi),
// never a face outside the box, so chunks of a grid can be merged apart.
VoxelFaces merged_faces(const OccupancyGrid& grid, const GridSpec& spec, const VoxelFilter& filter,
                        const VoxelIndex& lo, const VoxelIndex& hi);

enum class FaceMerging { PerVoxel, Greedy };

// A grid's exposed faces kept per chunk (blocks of chunk³ voxels), so an edit
// rebuilds only the chunks whose faces it can change: those holding a changed
// voxel and, for a voxel on a chunk's border, the chunk across that border
// (the shared face appears or disappears there). Keeps a copy of the labels to
// find what changed; spec and filter stay those of the last reset.
class ChunkedFaces {
 public:
  explicit ChunkedFaces(int chunk = 16, FaceMerging merging = FaceMerging::PerVoxel)
      : chunk_(chunk), merging_(merging) {}
  int chunk_size() const { return chunk_; }
  // Rebuilds every chunk.
  void reset(const OccupancyGrid& grid, const GridSpec& spec, const VoxelFilter& filter);
  void clear();
  struct Update {
    std::vector<size_t> changed;  // chunks holding a changed voxel (ascending)
    std::vector<size_t> rebuilt;  // those and their neighbours across a changed border voxel (ascending)
  };
  // `grid` has the dims of the last reset.
  Update update(const OccupancyGrid& grid);

  bool empty() const { return chunks_.empty(); }
  const VoxelIndex& chunk_dims() const { return chunk_dims_; }
  size_t chunk_count() const { return chunks_.size(); }
  const VoxelFaces& chunk(size_t c) const { return chunks_[c]; }
  size_t chunk_of(int i, int j, int k) const;
  // The chunk's voxel box [lo, hi).
  std::pair<VoxelIndex, VoxelIndex> chunk_box(size_t c) const;
  size_t face_count() const { return faces_; }  // quads
  size_t voxel_face_count() const { return voxel_faces_; }
  const OccupancyGrid& grid() const { return grid_; }
  const GridSpec& spec() const { return spec_; }
  const VoxelFilter& filter() const { return filter_; }

 private:
  void rebuild(const std::vector<size_t>& chunks);
  int chunk_;
  FaceMerging merging_;
  OccupancyGrid grid_;
  GridSpec spec_;
  VoxelFilter filter_;
  VoxelIndex chunk_dims_{0, 0, 0};
  std::vector<VoxelFaces> chunks_;
  size_t faces_ = 0, voxel_faces_ = 0;
};

struct VoxelHit {
  VoxelIndex voxel;
  double distance;  // along the ray from its origin, metres
};

// `origin` and `direction` in the ego frame; direction need not be unit.
std::optional<VoxelHit> first_voxel_on_ray(const OccupancyGrid& grid, const GridSpec& spec, const VoxelFilter& filter,
                                           const Eigen::Vector3d& origin, const Eigen::Vector3d& direction);

}  // namespace wildocc
