#include "core/editing/voxel_edit.h"

#include "core/ontology/ontology.h"

namespace wildocc {

void VoxelEdit::apply(OccupancyGrid& grid) const {
  for (const auto& c : changes) grid.labels()[c.index] = c.after;
}

void VoxelEdit::revert(OccupancyGrid& grid) const {
  for (auto c = changes.rbegin(); c != changes.rend(); ++c) grid.labels()[c->index] = c->before;
}

void VoxelEdit::Positions::rebuild(const std::vector<VoxelChange>& changes) {
  of.clear();
  of.reserve(changes.size());
  for (size_t n = 0; n < changes.size(); ++n) of[changes[n].index] = static_cast<uint32_t>(n);
  data = changes.data();
  size = changes.size();
}

void VoxelEdit::merge(const VoxelEdit& later) {
  if (!positions_.describes(changes)) positions_.rebuild(changes);
  bool changed_back = false;
  for (const auto& c : later.changes) {
    const auto [at, fresh] = positions_.of.try_emplace(c.index, static_cast<uint32_t>(changes.size()));
    if (fresh) changes.push_back(c);
    else changes[at->second].after = c.after;
    const VoxelChange& merged = changes[at->second];
    changed_back |= merged.before == merged.after;
  }
  // Rare within a stroke (its class is fixed while it lasts), so only then is
  // the whole edit walked; the order of the kept changes stays as it was.
  if (changed_back) {
    std::erase_if(changes, [](const VoxelChange& c) { return c.before == c.after; });
    positions_.rebuild(changes);
  }
  positions_.data = changes.data();
  positions_.size = changes.size();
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
