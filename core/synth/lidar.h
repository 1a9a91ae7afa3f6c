#pragma once
// An Ouster OS1-64-like LiDAR: organized scans of beams × columns records,
// range noise, dropouts stored as zero records, intensity by material, and
// per-point labels with configurable noise at class boundaries and at random.
#include <cstdint>
#include <vector>

#include "core/rellis/scan.h"
#include "core/synth/scene.h"

namespace wildocc::synth {

struct LidarConfig {
  int beams = 64;
  int columns = 2048;
  double fov_up_deg = 22.5, fov_down_deg = -22.5;
  double max_range = 100.0, min_range = 0.5;
  double range_noise = 0.02;     // metres, 1 σ along the beam
  double dropout = 0.02;         // random missing returns
  double water_dropout = 0.5;    // specular water returns are often lost
  double boundary_noise = 0.3;   // chance a point near a class boundary takes the neighbour's class
  double boundary_width = 0.15;  // metres: how near counts as near
  double random_noise = 0.005;   // chance a point takes a random class of the scene
  // Share of a scan's returns shipped unlabelled (raw 0, void), as a labeller
  // leaves them: the real RELLIS-3D scan the issue measured has 19 % void
  // (14,920 of 77,708 returns). Placed where real void falls, by a weight
  // per return (void_weight): far returns, foliage edges, grazing surfaces.
  // Only the shipped labels change; the truth and the returns stay as they
  // are, and 0 leaves a world exactly as it was before this setting existed.
  double void_share = 0.19;
};

// How much likelier than a near, square-on return of a solid surface a return
// is to be left unlabelled: (1 + (range / 20 m)²) — five times as likely at
// 40 m —, × 3 on foliage within 0.3 m of another class, × 2 when the beam
// meets the surface at under 15° (|cos| < 0.26). The factors are this
// generator's choice (no real scan here to fit them to), documented in
// docs/synthetic-world.md.
double void_weight(double range, bool foliage_edge, double incidence_cosine);

// Unit direction of (beam, column) in the os1 frame. Beam 0 is the highest;
// column 0 looks along +X and columns advance clockwise seen from above.
Eigen::Vector3d beam_direction(const LidarConfig& config, int beam, int column);

// Objects each ray from one origin may hit, bucketed by world azimuth, so a
// ray tests only the few objects in its direction.
class AzimuthIndex {
 public:
  AzimuthIndex(const Scene& scene, const Eigen::Vector3d& origin, double max_range, int bins = 720);
  const std::vector<int>& candidates(const Eigen::Vector3d& dir) const;

 private:
  std::vector<std::vector<int>> bins_;
};

struct SimulatedScan {
  std::vector<LidarPoint> records;    // beams × columns, zero records for no return
  std::vector<uint16_t> labels;       // noisy raw labels, what the dataset ships (0: left unlabelled)
  std::vector<uint16_t> true_labels;  // the class of the surface actually hit
  std::vector<Eigen::Vector3f> world_points;  // the returns in the world frame
  // Per return (as world_points): the true hit in the world frame, before the
  // range noise, and the record it was written to.
  std::vector<Eigen::Vector3f> true_world_points;
  std::vector<uint32_t> record_of_point;
};

SimulatedScan simulate_lidar(const Scene& scene, const Eigen::Isometry3d& world_from_sensor, const LidarConfig& config,
                             uint64_t seed, uint32_t scan_index);

}  // namespace wildocc::synth
