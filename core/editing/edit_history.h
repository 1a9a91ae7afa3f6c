#pragma once
// The undo history of a labels folder, kept across restarts in
// DIR/.wildocc/history.bin: the steps that led from the pipeline's grids to
// the saved ones, each with its voxel deltas and provenance. Written at every
// save (atomically); read when the folder opens, and used only if every scan
// it touches is still the grid that was saved then (grid_hash).
//
// Version 2 (written now): "WILDOCC-HISTORY-2\n", the body, then the FNV-1a
// (64 bits, little-endian) of everything before it. A file whose checksum
// does not match is refused: a flipped byte in a voxel index used to make the
// first undo write outside the grid (issue 34, fault 11).
// Version 1 ("WILDOCC-HISTORY-1\n", no checksum) is refused too, with its own
// message: a damaged version-1 file cannot be told from a good one, and what
// refusing costs is the undo steps saved before the upgrade, never a label
// (the grids and their provenance are saved apart from the history).
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "core/editing/voxel_edit.h"

namespace wildocc {

struct EditStep {
  struct Part {
    uint32_t frame;
    VoxelEdit edit;
    std::vector<uint8_t> provenance_before, provenance_after;  // one per change
  };
  std::string text;  // what the Undo history dock shows
  std::vector<Part> parts;
};

struct EditHistory {
  std::map<uint32_t, uint64_t>
      saved_hash;               // per touched frame: grid_hash of the grid saved with this history
  std::vector<EditStep> steps;  // oldest first
  bool operator==(const EditHistory&) const = default;
};

std::filesystem::path edit_history_path(const std::filesystem::path& labels_dir);
// Atomic; creates DIR/.wildocc.
void write_edit_history(const std::filesystem::path& file, const EditHistory& history);
// Throws DataError naming the file for anything truncated, corrupt, of
// version 1 or not ours. Voxel indices are not range-checked: use the
// overload below wherever the history will be applied to grids.
EditHistory read_edit_history(const std::filesystem::path& file);
// The same, and a DataError for any change whose voxel index is not below
// `voxel_count` (the grid the history's scans are edited on).
EditHistory read_edit_history(const std::filesystem::path& file, size_t voxel_count);

}  // namespace wildocc
