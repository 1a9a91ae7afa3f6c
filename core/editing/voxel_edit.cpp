#include "core/editing/voxel_edit.h"

#include <unordered_map>

#include "core/ontology/ontology.h"

namespace wildocc {

void VoxelEdit::apply(OccupancyGrid& grid) const {
  for (const auto& c : changes) grid.labels()[c.index] = c.after;
}

void VoxelEdit::revert(OccupancyGrid& grid) const {
  for (auto c = changes.rbegin(); c != changes.rend(); ++c) grid.labels()[c->index] = c->before;
}

void VoxelEdit::merge(const VoxelEdit& later) {
  std::unordered_map<uint32_t, size_t> at;
  at.reserve(changes.size() + later.size());
  for (size_t n = 0; n < changes.size(); ++n) at[changes[n].index] = n;
  for (const auto& c : later.changes) {
    if (auto it = at.find(c.index); it != at.end()) changes[it->second].after = c.after;
    else {
      at[c.index] = changes.size();
      changes.push_back(c);
    }
  }
  std::erase_if(changes, [](const VoxelChange& c) { return c.before == c.after; });
}

VoxelEdit make_label_edit(const OccupancyGrid& grid, const std::vector<uint32_t>& voxels, uint8_t label,
                          const EditRules& rules, bool occupied_only) {
  VoxelEdit edit;
  for (uint32_t v : voxels) {
    if (v >= grid.size()) continue;
    const uint8_t current = grid.labels()[v];
    if (current == label || !rules.allows(current)) continue;
    if (occupied_only && current == kEmpty) continue;
    edit.changes.push_back({v, current, label});
  }
  return edit;
}

}  // namespace wildocc
