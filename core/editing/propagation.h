#pragma once
// "Apply to window": every scan of a window is cut from one world-frame
// reconstruction, so a fix made in one scan holds wherever another scan sees
// the same place. An edit is carried through the world frame: each changed
// voxel's centre goes world → target ego → the target voxel holding it, which
// takes the new label when it holds the label the fix replaced.
#include <Eigen/Geometry>

#include "core/editing/voxel_edit.h"
#include "core/grid/grid_spec.h"

namespace wildocc {

VoxelEdit carry_edit(const VoxelEdit& edit, const GridSpec& spec, const Eigen::Isometry3d& source_world_from_ego,
                     const Eigen::Isometry3d& target_world_from_ego, const OccupancyGrid& target, const EditRules& rules);

}  // namespace wildocc
