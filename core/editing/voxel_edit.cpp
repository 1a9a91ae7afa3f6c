#include "core/editing/voxel_edit.h"

#include "core/ontology/ontology.h"

namespace wildocc {

namespace {
// Empty and ignore are never drawn: no tool sees them as a voxel.
bool unseen(uint8_t label) { return label == kEmpty || label == kIgnore; }

VoxelIndex unravel(const OccupancyGrid& grid, uint32_t v) {
  const auto ny = static_cast<uint32_t>(grid.dims()[1]), nz = static_cast<uint32_t>(grid.dims()[2]);
  return {static_cast<int>(v / (ny * nz)), static_cast<int>(v / nz % ny), static_cast<int>(v % nz)};
}

// Every edit is built here, so the rules are applied the same way whatever
// the tool; `target_of(v)` is the label voxel v should take.
template <class TargetOf>
VoxelEdit make_edit(const OccupancyGrid& grid, const std::vector<uint32_t>& voxels, const EditRules& rules,
                    bool occupied_only, TargetOf target_of) {
  VoxelEdit edit;
  for (uint32_t v : voxels) {
    if (v >= grid.size()) continue;
    const uint8_t current = grid.labels()[v], target = target_of(v);
    if (current == target || (occupied_only && unseen(current))) continue;
    const VoxelIndex at = unravel(grid, v);
    if (!rules.allows(current, at[0], at[1], at[2])) continue;
    edit.changes.push_back({v, current, target});
  }
  return edit;
}
}  // namespace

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

bool EditRules::allows(uint8_t current, int i, int j, int k) const {
  if (!allows(current)) return false;
  // Air is filled only where the labeller sees the space (inside the z-slice
  // and the clipping box); a voxel of a class changes only if it is drawn.
  return unseen(current) ? view.in_box(i, j, k) : view.shows(current, i, j, k);
}

VoxelEdit make_label_edit(const OccupancyGrid& grid, const std::vector<uint32_t>& voxels, uint8_t label,
                          const EditRules& rules, bool occupied_only) {
  return make_edit(grid, voxels, rules, occupied_only, [label](uint32_t) { return label; });
}

VoxelEdit make_prediction_edit(const OccupancyGrid& grid, const OccupancyGrid& prediction,
                               const std::vector<uint32_t>& voxels, const EditRules& rules) {
  if (prediction.dims() != grid.dims()) return {};
  // The prediction may add voxels where the labels have none: air is filled too.
  return make_edit(grid, voxels, rules, false, [&prediction](uint32_t v) { return prediction.labels()[v]; });
}

}  // namespace wildocc
