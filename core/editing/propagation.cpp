#include "core/editing/propagation.h"

#include <unordered_set>

namespace wildocc {

VoxelEdit carry_edit(const VoxelEdit& edit, const GridSpec& spec, const Eigen::Isometry3d& source_world_from_ego,
                     const Eigen::Isometry3d& target_world_from_ego, const OccupancyGrid& target, const EditRules& rules) {
  const Eigen::Isometry3d target_from_source = target_world_from_ego.inverse() * source_world_from_ego;
  VoxelEdit out;
  std::unordered_set<uint32_t> taken;  // two source voxels may land in one target voxel: the first wins
  for (const auto& change : edit.changes) {
    const VoxelIndex s = spec.unravel(change.index);
    const auto t = spec.voxel_of(target_from_source * spec.center(s[0], s[1], s[2]));
    if (!t) continue;
    const auto index = static_cast<uint32_t>(spec.linear_index((*t)[0], (*t)[1], (*t)[2]));
    const uint8_t current = target.labels()[index];
    if (current != change.before || !rules.allows(current) || !taken.insert(index).second) continue;
    out.changes.push_back({index, current, change.after});
  }
  return out;
}

}  // namespace wildocc
