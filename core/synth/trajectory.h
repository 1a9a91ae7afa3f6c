#pragma once
// The robot's drive along the trail: 10 Hz poses of the os1 LiDAR in the
// world frame, with pitch and roll from the terrain under the wheels.
#include "core/rellis/poses.h"
#include "core/synth/scene.h"

namespace wildocc::synth {

struct TrajectoryConfig {
  double speed = 2.0;          // m/s, RELLIS's Warthog on trails
  double rate_hz = 10.0;
  double sensor_height = 1.1;  // os1 origin above the ground
  double start_x = 2.0;
  double wheelbase = 1.2, track = 1.0;
};

// Pose of the robot body (x forward, y left, z up) at trail abscissa x.
Eigen::Isometry3d body_pose_at(const Scene& scene, double x, const TrajectoryConfig& config);
// os1 frame → world for `scans` consecutive scans. The os1 frame's +X points
// backwards (the camera looks along −X), so os1 = body rotated 180° in yaw.
Poses make_trajectory(const Scene& scene, int scans, const TrajectoryConfig& config);
// Trail length the drive needs, with room for the grid ahead of the last scan.
double trail_length_for(int scans, const TrajectoryConfig& config);

}  // namespace wildocc::synth
