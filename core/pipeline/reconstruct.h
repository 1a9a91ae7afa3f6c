#pragma once
// Stages 3–4: normals oriented toward each point's own sensor, screened
// Poisson reconstruction (Open3D), trimming by density quantile and/or by
// distance to the input points.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/formats/cloud_io.h"
#include "core/pipeline/mesh_components.h"

namespace wildocc {

struct PoissonSettings {
  int depth = 8;
  int normal_k = 50;
  std::string trim = "both";  // distance | density | both | none
  double trim_distance = 0.15;
  double density_quantile = 0.10;
  double memory_cap_bytes = 0;    // refuse above this estimate; 0: no cap
  // > 0: the depth is chosen from the points' extent so that the octree's
  // finest cell is at most this many metres (depth_for_cell); 0: `depth`.
  double finest_cell = 0;
  // > 0: the points are cut into square XY tiles of this side (metres), each
  // reconstructed on its own with `tile_margin` metres of its neighbours'
  // points around it and keeping the faces whose centroid lies in the tile;
  // with finest_cell, each tile's depth is chosen from its own extent.
  // 0: one reconstruction over all the points.
  double tile = 0;
  double tile_margin = 3.0;
};

struct SurfaceResult {
  TriangleMesh mesh;  // world frame
  int depth = 0;      // the Poisson depth used
  double cell = 0;    // its finest octree cell, metres
  size_t input_points = 0, faces_untrimmed = 0;
  double seconds_normals = 0, seconds_poisson = 0, seconds_trim = 0;
  double estimated_bytes = 0;
  size_t tiles = 1;              // reconstructions run (tiled: tiles holding enough points)
  size_t points_in_empty_tiles = 0;  // tiled: points of tiles too sparse for a surface
  // Tiled: pairs of vertices on the open edges of two tiles' meshes, within
  // kSeamReach of their finer tile's cell, each such vertex with its nearest
  // of another tile. Each tile is its own solve and shares no vertex with its
  // neighbours, so a piece a seam cuts is two pieces without them
  // (without_small_pieces takes them).
  VertexLinks seam_links;
};

// How far apart, in finest cells, two tiles' edge vertices may lie and still
// be one surface meeting at a seam: across the seam of test_tile_seams'
// plate the nearest edge vertices lie 0.37 cells apart (median), 0.73 (90 %).
inline constexpr double kSeamReach = 2.0;

// Open3D's Poisson fits the points' bounding box, scaled by 1.1, into a cube
// of side 2^depth finest cells. The smallest depth (1–16) whose cell is at
// most `cell` metres, and the cell a depth gives.
inline constexpr double kPoissonScale = 1.1;
int depth_for_cell(const std::vector<Eigen::Vector3f>& points, double cell);
double cell_of_depth(const std::vector<Eigen::Vector3f>& points, int depth);

// Estimated peak memory of a Poisson run, from MEASURED.md's Open3D figures
// (0.18 KB a point at depth 8, 0.9 KB at 10, 4.4 KB at 13).
double estimated_poisson_bytes(size_t points, int depth);

// `origins[i]` is the sensor position point i was seen from. `normals`:
// estimated before (GtConfig::normals = range_image), Zero where there is
// none — those points, or all without it, get the k-NN plane fit. Throws
// Error when there are too few points or the memory estimate exceeds the cap.
SurfaceResult reconstruct_surface(const std::vector<Eigen::Vector3f>& points, const std::vector<Eigen::Vector3f>& origins,
                                  const PoissonSettings& settings, const std::string& what,
                                  const std::vector<Eigen::Vector3f>* normals = nullptr);

// The same, cut into tiles when `settings.tile` > 0 (one reconstruction when
// the points fit in one tile). Normals are estimated once over all the points.
SurfaceResult reconstruct_tiled(const std::vector<Eigen::Vector3f>& points, const std::vector<Eigen::Vector3f>& origins,
                                const PoissonSettings& settings, const std::string& what,
                                const std::vector<Eigen::Vector3f>* normals = nullptr);

// One reconstruction's input, for reconstruct_surfaces.
// Fewer points than this make no surface worth solving: refused for a mesh,
// skipped for a tile, and a non-ground mesh of fewer is not attempted.
inline constexpr size_t kFewestSurfacePoints = 50;

struct SurfaceJob {
  const std::vector<Eigen::Vector3f>& points;
  const std::vector<Eigen::Vector3f>& origins;
  PoissonSettings settings;
  std::string what;
  const std::vector<Eigen::Vector3f>* normals = nullptr;
};

// Several reconstructions, each tiled or not, with all their Poisson solves
// (one per job, or one per tile) spread over up to `processes` processes:
// with `processes` ≥ 2 each solve runs in a forked child on one thread
// (PoissonRecon's globals allow one solve per process), costliest first;
// else one after the other here. The meshes, in the jobs' order, are those
// reconstruct_tiled gives for each job alone, whatever `processes` is. Solves
// whose memory estimates together pass the cap run one at a time. The
// children's memory is not in this process's peak RSS.
std::vector<SurfaceResult> reconstruct_surfaces(const std::vector<SurfaceJob>& jobs, int processes);

// Unoriented normals of the plane through each point's k nearest points
// (nanoflann), UnitZ where fewer than 3 are found; `only` restricts the fit
// to those points (the others keep UnitZ).
std::vector<Eigen::Vector3d> plane_normals(const std::vector<Eigen::Vector3f>& points, size_t k,
                                           const std::vector<size_t>* only = nullptr);

// Memory available to this process now (MemAvailable), bytes.
double available_memory_bytes();

}  // namespace wildocc
