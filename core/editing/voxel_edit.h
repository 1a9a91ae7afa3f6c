#pragma once
// A manual edit of one scan's grid, stored as voxel deltas (index, before,
// after: 6 bytes a voxel) so that hundreds of undo steps cost little memory.
// Rules decide which voxels an edit may touch: locked classes are never
// overwritten, "only relabel A → B" restricts an edit to voxels of A, and
// every tool edits only what the view shows (docs/label-editing.md).
#include <array>
#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

#include "core/grid/occupancy_grid.h"
#include "core/grid/voxel_geometry.h"

namespace wildocc {

// Every grid is within kMaxGridVoxels (grid_spec.h), so a linear index fits.
static_assert(kMaxGridVoxels - 1 <= UINT32_MAX, "voxel indices are stored as uint32");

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
  // This edit followed by `later`, one change per voxel (a brush stroke's
  // dabs); voxels changed back to what they were are dropped. Costs later's
  // size, not this edit's: a stroke's dabs stay cheap however long it gets.
  void merge(const VoxelEdit& later);

 private:
  // Where each voxel's change sits in `changes`, kept from one merge to the
  // next. A cache: rebuilt when `changes` was altered other than by merge
  // (its size or buffer moved), and never copied or moved, so an edit kept
  // on the undo stack does not carry it.
  struct Positions {
    std::unordered_map<uint32_t, uint32_t> of;
    const VoxelChange* data = nullptr;
    size_t size = 0;
    Positions() = default;
    // noexcept, so that containers of edits (undo parts) move them rather than copy.
    Positions(const Positions&) noexcept {}
    Positions& operator=(const Positions&) noexcept {
      of.clear();
      data = nullptr;
      size = 0;
      return *this;
    }
    bool describes(const std::vector<VoxelChange>& changes) const {
      return data == changes.data() && size == changes.size();
    }
    void rebuild(const std::vector<VoxelChange>& changes);
  };
  Positions positions_;
};

struct EditRules {
  std::array<bool, 256> locked{};      // true: voxels of this class are never changed
  std::optional<uint8_t> only_from;    // set: only voxels of this class are changed
  // What the view shows (legend visibility, z-slice, clipping box); the
  // default shows every class everywhere. Propagation to other scans
  // (carry_edit) does not use it: those voxels sit elsewhere in their grid.
  VoxelFilter view;
  // The class rules alone: locks and "only relabel".
  bool allows(uint8_t current) const { return !locked[current] && (!only_from || *only_from == current); }
  // The one decision every tool's edit goes through ("edit what you see"):
  // the class rules, and a voxel of a class changes only where it is shown;
  // empty (and ignore) voxels, never drawn, only inside the z-slice and the box.
  bool allows(uint8_t current, int i, int j, int k) const;
};

// The edit that sets `voxels` to `label`, leaving out voxels the rules
// protect and voxels that already hold it. `occupied_only`: empty and ignore
// voxels are left alone (a brush relabels or erases what is there; it does
// not fill air).
VoxelEdit make_label_edit(const OccupancyGrid& grid, const std::vector<uint32_t>& voxels, uint8_t label,
                          const EditRules& rules, bool occupied_only);

// The edit that sets `voxels` to what `prediction` (OFFOcc's grid of the same
// scan) says, occupied or empty, under the same rules; nothing when the
// prediction's dims differ from the grid's.
VoxelEdit make_prediction_edit(const OccupancyGrid& grid, const OccupancyGrid& prediction,
                               const std::vector<uint32_t>& voxels, const EditRules& rules);

}  // namespace wildocc
