#pragma once
// Pre-labels from a model that never overwrite what was seen (issue 39,
// item 7; OpenOccupancy's augment-and-purify rule: a prediction may augment
// the LiDAR-based labels, never overwrite them). A voxel takes the
// prediction's class only when the labels hold it empty, the LiDAR never
// observed it (mask_lidar = 0) and no person edited it; it is then marked
// "accepted prediction" in the provenance.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/editing/voxel_edit.h"
#include "core/grid/occupancy_grid.h"

namespace wildocc {

// The edit that fills those voxels of `labels` with `prediction`'s class
// (occupied: neither empty nor 255). `observed`: mask_lidar; `provenance`:
// one byte a voxel (edited_labels.h).
VoxelEdit prelabel_edit(const OccupancyGrid& labels, const std::vector<uint8_t>& observed, const std::vector<uint8_t>& provenance,
                        const OccupancyGrid& prediction);

// Voxels where the prediction differs (and is not 255) but the rule keeps the
// labels: `observed` ones the LiDAR saw, `hand` ones a person edited.
struct PrelabelKept {
  uint64_t observed = 0, hand = 0;
};
PrelabelKept prelabel_kept(const OccupancyGrid& labels, const std::vector<uint8_t>& observed,
                           const std::vector<uint8_t>& provenance, const OccupancyGrid& prediction);

struct PrelabelReport {
  size_t scans = 0, scans_changed = 0;
  uint64_t voxels_filled = 0;
  uint64_t kept_observed = 0;  // voxels the prediction would change that the LiDAR saw (left as they are)
  uint64_t kept_hand = 0;      // ... that a person edited (left as they are)
  std::vector<std::string> skipped;  // "000123: no mask_lidar ..." — scans not touched, and why
};

// Every scan of LABELS with a prediction of the same stem in PREDICTIONS
// (read in each folder's recorded format, on LABELS' grid): the edit applied
// and saved (atomically, the automatic grid kept on the first save, as the
// studio saves). A scan without mask_lidar is skipped (what was seen is
// unknown), and listed. Holds LABELS' folder lock meanwhile (a studio with
// the folder open for editing refuses it). Throws DataError for unreadable
// folders or files.
PrelabelReport prelabel_folder(const std::filesystem::path& labels, const std::filesystem::path& predictions);

}  // namespace wildocc
