#pragma once
// What the visibility masks (docs/conventions.md, "Visibility masks") say of
// a grid's voxels, for the studio's Visibility layer, its "hide unobserved"
// toggle and its Properties panel.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/grid/occupancy_grid.h"

namespace wildocc {

// The kinds of the Visibility layer (a grid of these instead of classes).
enum VisibilityKind : uint8_t {
  kVisibilityNone = 0,        // free and unobserved: not shown
  kOccupiedObserved = 1,      // occupied, seen by the LiDAR or the camera
  kOccupiedUnobserved = 2,    // occupied, seen by neither
  kObservedFree = 3,          // free, seen by either
};

struct VisibilityCounts {
  size_t occupied_observed = 0, occupied_unobserved = 0, observed_free = 0;
};

// mask_lidar OR mask_camera of `masks` (either alone when only it is there);
// empty when it holds neither.
std::optional<std::vector<uint8_t>> observed_voxels(const OccupancyGrid& masks);

// Each voxel of `labels` as a VisibilityKind, by `observed` (one byte a voxel).
OccupancyGrid visibility_grid(const OccupancyGrid& labels, const std::vector<uint8_t>& observed,
                              VisibilityCounts* counts = nullptr);

// Empties every voxel `observed` says nobody saw.
void hide_unobserved(OccupancyGrid& grid, const std::vector<uint8_t>& observed);

// "LiDAR and camera", "LiDAR", "camera" or "neither" for voxel v by the masks
// `masks` holds; empty when it holds none.
std::string observed_by(const OccupancyGrid& masks, size_t v);

}  // namespace wildocc
