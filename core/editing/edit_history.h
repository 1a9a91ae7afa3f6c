#pragma once
// The undo history of a labels folder, kept across restarts in
// DIR/.wildocc/history.bin: the steps that led from the pipeline's grids to
// the saved ones, each with its voxel deltas and provenance. Written at every
// save (atomically); read when the folder opens, and used only if every scan
// it touches is still the grid that was saved then (grid_hash).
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
// Throws DataError naming the file for anything truncated, corrupt or not ours.
EditHistory read_edit_history(const std::filesystem::path& file);

}  // namespace wildocc
