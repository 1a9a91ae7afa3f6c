#pragma once
// The occupancy grid's geometry (SPEC §2): range and voxel size in the ego
// frame, and the sensor (os1) → ego transform. See docs/conventions.md.
#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>

namespace wildocc {

using VoxelIndex = std::array<int, 3>;

// The largest grid any reader accepts: 2^30 voxels (1 GiB of labels, 16x the
// paper's 256×256×32 world-scale grids). It keeps a linear voxel index inside
// the uint32 the editing, journals and side files store, and turns a header
// asking for an absurd grid (voxel size 0.0005 m) into a clear refusal instead
// of bad_alloc.
constexpr size_t kMaxGridVoxels = size_t(1) << 30;
// Throws Error unless every extent is positive and their product is at most
// kMaxGridVoxels.
void check_grid_dims(const VoxelIndex& dims);

struct GridSpec {
  Eigen::Vector3d min{0.0, -10.0, -2.0};  // ego frame, metres
  double voxel_size = 0.2;
  VoxelIndex dims{100, 100, 40};
  // os1 → ego. The paper's ego +x is the camera's viewing direction, which is
  // −X of the os1 frame: a 180° yaw.
  Eigen::Isometry3d sensor_to_ego = default_sensor_to_ego();

  static Eigen::Isometry3d default_sensor_to_ego();
  static GridSpec paper_default() { return GridSpec{}; }
  // Named grids: "paper" (the default above), "wildocc-v1" (the published
  // labels' grid: the same voxels indexed in the raw os1 frame, [-20,-10,-2,
  // 0,10,6]), "wildocc-v2" (the WildOcc repository's current config.yaml,
  // [0,-16,-2,32,16,6] at 0.2 m, 160x160x40; its frame is undocumented and
  // taken to be ego, as x ≥ 0 only makes sense ahead of the camera).
  // Throws Error for another name.
  static GridSpec preset(const std::string& name);
  static bool is_preset(const std::string& name);
  // A preset name or a grid YAML file.
  static GridSpec from_name_or_file(const std::string& name_or_file);
  // Range [xmin ymin zmin xmax ymax zmax]; throws Error unless each extent is
  // a whole number of voxels and the grid is within kMaxGridVoxels.
  static GridSpec from_range(const std::array<double, 6>& range, double voxel_size);

  Eigen::Vector3d max() const { return min + voxel_size * Eigen::Vector3d(dims[0], dims[1], dims[2]); }
  size_t voxel_count() const { return static_cast<size_t>(dims[0]) * dims[1] * dims[2]; }
  bool contains(int i, int j, int k) const {
    return i >= 0 && j >= 0 && k >= 0 && i < dims[0] && j < dims[1] && k < dims[2];
  }
  // C order over (x, y, z): k varies fastest.
  size_t linear_index(int i, int j, int k) const {
    return (static_cast<size_t>(i) * static_cast<size_t>(dims[1]) + static_cast<size_t>(j)) *
               static_cast<size_t>(dims[2]) + static_cast<size_t>(k);
  }
  VoxelIndex unravel(size_t linear) const;
  // Voxel (i,j,k) covers [min + i·s, min + (i+1)·s).
  std::optional<VoxelIndex> voxel_of(const Eigen::Vector3d& p_ego) const;
  Eigen::Vector3d center(int i, int j, int k) const {
    return min + voxel_size * Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5);
  }
  bool same_geometry(const GridSpec& other, double tolerance = 1e-6) const;
  std::string describe() const;

  // YAML: {range: [6 numbers], voxel_size: s, sensor_to_ego: [12 numbers, row-major 3×4]}.
  static GridSpec from_yaml_file(const std::filesystem::path& file);
  std::string to_yaml() const;
};

}  // namespace wildocc
