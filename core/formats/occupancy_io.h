#pragma once
// Occupancy grid files users already have (SPEC §3):
//   wildocc        one .npy, int64 (n,4) rows [i, j, k, label], occupied voxels only
//   nuscenes       the same with rows [k, j, i, label] (OpenOccupancy, z first)
//   semantickitti  NNNNNN.bin/.invalid/.occluded bit-packed MSB first + .label uint16
//   occ3d          labels.npz with uint8 semantics, mask_lidar, mask_camera
//   wildocc-v1     the published WildOcc labels: int64 (n,4) rows [i, j, k, raw
//                  RELLIS-3D id] on GridSpec::preset("wildocc-v1") (raw os1
//                  frame); read into, and written from, any aligned grid
//   ply / pcd      voxel centres as a coloured, labelled point cloud (export only)
#include <filesystem>
#include <set>
#include <optional>
#include <string>
#include <vector>

#include "core/grid/grid_spec.h"
#include "core/grid/occupancy_grid.h"

namespace wildocc {

class Ontology;

enum class OccupancyFormat { WildOcc, NuScenes, SemanticKitti, Occ3D, Ply, Pcd, WildOccV1 };

std::string format_name(OccupancyFormat format);
// Throws Error for an unknown name.
OccupancyFormat parse_format(const std::string& name);
// The names parse_format takes, for option checks and help texts.
std::vector<std::string> format_names();
// From the file name: .npz → occ3d, .bin/.label → semantickitti, .npy → wildocc,
// .ply, .pcd. Empty when the extension says nothing.
std::optional<OccupancyFormat> guess_format(const std::filesystem::path& file);

struct OccupancyIoOptions {
  // Occ3D marks free voxels with its own "free" id (17 in Occ3D-nuScenes).
  int occ3d_free_label = 17;
  // Which of a grid's masks (mask_lidar, mask_camera, ...) to read: unset,
  // every one; set, only those named (empty: none). The compressed ones cost
  // most of a read (an Occ3D .npz: four arrays, one of them the labels).
  std::optional<std::set<std::string>> masks;
  bool wants_mask(const std::string& name) const { return !masks || masks->count(name); }
};

// NNNNNN.npy (and the studio's NNNNNN.auto.npy) → NNNNNN_masks.npz: where
// `wildocc generate` puts a scan's visibility masks (mask_lidar,
// mask_camera). A wildocc-format read takes them from there when it exists.
std::filesystem::path masks_file_beside(const std::filesystem::path& labels_file);

// Reads a grid of the given dimensions. Throws DataError naming the file for a
// wrong dtype or shape, indices outside the grid, or class ids the ontology's
// occupancy classes lack. A label 0 in a WildOcc/nuScenes row means noise → 255.
OccupancyGrid read_occupancy(const std::filesystem::path& file, OccupancyFormat format, const GridSpec& grid,
                             const Ontology& ontology, const OccupancyIoOptions& options = {});
// Atomic. For semantickitti, `file` is any of the four paths or the stem.
void write_occupancy(const std::filesystem::path& file, const OccupancyGrid& grid, OccupancyFormat format,
                     const GridSpec& spec, const Ontology& ontology, const OccupancyIoOptions& options = {});

}  // namespace wildocc

namespace wildocc {
struct PointCloud;
// Voxel centres (ego frame) of the non-empty voxels, labelled and coloured by class.
PointCloud grid_to_voxel_cloud(const OccupancyGrid& grid, const GridSpec& spec, const Ontology& ontology);
// The inverse: each labelled point sets the voxel it falls in; points outside
// the grid or without a known class are errors naming `origin`.
OccupancyGrid voxel_cloud_to_grid(const PointCloud& cloud, const GridSpec& spec, const Ontology& ontology,
                                  const std::filesystem::path& origin);
}  // namespace wildocc
