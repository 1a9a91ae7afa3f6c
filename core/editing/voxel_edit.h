#pragma once
// A manual edit of one scan's grid, stored as voxel deltas (index, before,
// after: 6 bytes a voxel) so that hundreds of undo steps cost little memory.
// Rules decide which voxels an edit may touch: locked classes are never
// overwritten, and "only relabel A → B" restricts an edit to voxels of A.
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "core/grid/occupancy_grid.h"

namespace wildocc {

struct VoxelChange {
  uint32_t index;  // linear, C order (docs/conventions.md)
  uint8_t before, after;
  bool operator==(const VoxelChange&) const = default;
};

struct VoxelEdit {
  std::vector<VoxelChange> changes;
  bool empty() const { return changes.empty(); }
  size_t size() const { return changes.size(); }
  void apply(OccupancyGrid& grid) const;
  void revert(OccupancyGrid& grid) const;
  // This edit followed by `later`, one change per voxel (a brush stroke's dabs).
  void merge(const VoxelEdit& later);
};

struct EditRules {
  std::array<bool, 256> locked{};      // true: voxels of this class are never changed
  std::optional<uint8_t> only_from;    // set: only voxels of this class are changed
  bool allows(uint8_t current) const { return !locked[current] && (!only_from || *only_from == current); }
};

// The edit that sets `voxels` to `label`, leaving out voxels the rules
// protect and voxels that already hold it. `occupied_only`: empty voxels are
// left alone (a brush relabels or erases what is there; it does not fill air).
VoxelEdit make_label_edit(const OccupancyGrid& grid, const std::vector<uint32_t>& voxels, uint8_t label,
                          const EditRules& rules, bool occupied_only);

}  // namespace wildocc
