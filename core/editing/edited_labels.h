#pragma once
// Saving hand-edited grids without ever losing the automatic result or an
// edit (docs/label-editing.md):
//   DIR/NNNNNN.npy               the edited grid, WildOcc rows, written atomically
//   DIR/NNNNNN.auto.npy          the pipeline's grid, kept by the first save
//   DIR/NNNNNN_provenance.npz    voxels (u4 linear index) and provenance (u1) of every voxel not from the vote
//   DIR/.journal/NNNNNN.edits    unsaved edits, rewritten atomically every few seconds while editing
#include <cstdint>
#include <filesystem>

#include "core/formats/occupancy_io.h"
#include <optional>
#include <vector>

#include "core/grid/grid_spec.h"
#include "core/grid/occupancy_grid.h"

namespace wildocc {

enum Provenance : uint8_t { kFromVote = 0, kManualEdit = 1, kAcceptedPrediction = 2 };

std::filesystem::path edited_path(const std::filesystem::path& dir, uint32_t frame);
std::filesystem::path automatic_path(const std::filesystem::path& dir, uint32_t frame);
std::filesystem::path provenance_path(const std::filesystem::path& dir, uint32_t frame);
std::filesystem::path journal_path(const std::filesystem::path& dir, uint32_t frame);

// FNV-1a over the labels: ties a journal to the saved grid it applies to.
uint64_t grid_hash(const OccupancyGrid& grid);

// Keeps NNNNNN.auto.npy on the first save, then writes the grid and its
// provenance; removes the scan's journal once both are on disk.
// `format`: the folder's (a published wildocc-v1 folder stays wildocc-v1).
void save_edited_scan(const std::filesystem::path& dir, uint32_t frame, const GridSpec& spec, const OccupancyGrid& grid,
                      const std::vector<uint8_t>& provenance, OccupancyFormat format = OccupancyFormat::WildOcc);

// One provenance byte per voxel; all kFromVote when there is no side file.
std::vector<uint8_t> read_provenance(const std::filesystem::path& dir, uint32_t frame, size_t voxel_count);

struct Journal {
  uint64_t base_hash = 0;  // grid_hash of the saved grid the entries apply to
  struct Entry {
    uint32_t voxel;
    uint8_t label, provenance;
  };
  std::vector<Entry> entries;  // voxels that differ from the saved grid (label or provenance)
};

// Atomic: a kill mid-write leaves the previous journal whole.
void write_journal(const std::filesystem::path& file, const OccupancyGrid& saved, const OccupancyGrid& current,
                   const std::vector<uint8_t>& saved_provenance, const std::vector<uint8_t>& provenance);
// Throws DataError for a truncated or corrupt journal.
Journal read_journal(const std::filesystem::path& file, size_t voxel_count);
// Frames with a journal in DIR/.journal.
std::vector<uint32_t> journaled_frames(const std::filesystem::path& dir);

}  // namespace wildocc
