#pragma once
// The exact semantic occupancy of a scan's grid, computed from the scene
// geometry (not from the LiDAR), and the masks beside it. What counts as
// occupied is documented in docs/synthetic-world.md.
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "core/grid/grid_spec.h"
#include "core/grid/ray_visibility.h"
#include "core/grid/occupancy_grid.h"
#include "core/rellis/calibration.h"
#include "core/synth/scene.h"

namespace wildocc {
class CameraMasker;
}

namespace wildocc::synth {

// Every LiDAR return of a window of scans, in the world frame, deduplicated
// at 5 cm and bucketed in 4 m tiles for the per-scan grid queries.
class ObservedCells {
 public:
  static constexpr double kCell = 0.05;
  void add(const std::vector<Eigen::Vector3f>& world_points);
  void finish();  // sorts and deduplicates; call before querying
  // Calls visit(world_point) for each observed cell centre in the xy box.
  template <typename Visit>
  void for_each_in(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, Visit visit) const;
  size_t size() const;

 private:
  static int64_t tile_key(int64_t tx, int64_t ty) { return (tx << 32) ^ (ty & 0xFFFFFFFF); }
  std::unordered_map<int64_t, std::vector<uint64_t>> tiles_;
};

// Occupancy ids per voxel of the scan's grid (ego frame = sensor_to_ego · os1).
OccupancyGrid compute_truth(const Scene& scene, const Eigen::Isometry3d& world_from_sensor, const GridSpec& spec,
                            const Ontology& ontology);
// mask_lidar_hits: voxels holding at least one return of the window (what
// "observed" meant before issue 36; the accuracy tables' observed columns
// and eval --causes keep it).
void add_hits_mask(OccupancyGrid& grid, const ObservedCells& observed, const Eigen::Isometry3d& world_from_sensor,
                   const GridSpec& spec);
// mask_lidar: the voxels of the scan's grid that some ray of the window
// (world frame: sensor origin to true hit) passes through or ends in, by
// exact traversal in this grid (docs/conventions.md, "Visibility masks").
void add_lidar_mask(OccupancyGrid& grid, const std::vector<LidarRay>& rays, const Eigen::Isometry3d& world_from_sensor,
                    const GridSpec& spec);
// mask_camera: the voxels a ray of the camera through any pixel reaches
// before or at the first truth-occupied voxel (camera_masks.h; the synth
// gives `camera` every pixel of the image).
void add_camera_mask(OccupancyGrid& grid, const CameraMasker& camera);

// --- implementation of the template ---------------------------------------
namespace detail {
inline constexpr int64_t kTileCells = 80;  // 4 m tiles of 5 cm cells
inline constexpr int64_t kBias = 1 << 20;
inline Eigen::Vector3d cell_centre(uint64_t key) {
  const auto ix = static_cast<int64_t>(key >> 42) - kBias, iy = static_cast<int64_t>((key >> 21) & 0x1FFFFF) - kBias,
             iz = static_cast<int64_t>(key & 0x1FFFFF) - kBias;
  return ObservedCells::kCell * Eigen::Vector3d(ix + 0.5, iy + 0.5, iz + 0.5);
}
}  // namespace detail

template <typename Visit>
void ObservedCells::for_each_in(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, Visit visit) const {
  const double tile = kCell * detail::kTileCells;
  for (auto tx = static_cast<int64_t>(std::floor(lo.x() / tile)); tx <= static_cast<int64_t>(std::floor(hi.x() / tile)); ++tx)
    for (auto ty = static_cast<int64_t>(std::floor(lo.y() / tile)); ty <= static_cast<int64_t>(std::floor(hi.y() / tile)); ++ty) {
      auto it = tiles_.find(tile_key(tx, ty));
      if (it == tiles_.end()) continue;
      for (uint64_t key : it->second) visit(detail::cell_centre(key));
    }
}

}  // namespace wildocc::synth
