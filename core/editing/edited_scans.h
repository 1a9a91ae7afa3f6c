#pragma once
// The edited grids of a labels folder, without any GUI: per scan touched so
// far, the grid last saved and the grid as edited (each with its provenance),
// loaded from the folder on first use; applying and reverting voxel edits;
// which scans are dirty; saving them; their crash journals. The studio's
// LabelEditor adds the undo stack and the journal timer on top.
#include <filesystem>
#include <map>
#include <memory>
#include <vector>

#include "core/editing/voxel_edit.h"
#include "core/formats/occupancy_io.h"
#include "core/grid/grid_spec.h"
#include "core/grid/occupancy_grid.h"

namespace wildocc {

class Sequence;

class EditedScans {
 public:
  struct Scan {
    OccupancyGrid saved, current;
    std::vector<uint8_t> saved_provenance, provenance;
    bool dirty() const { return current != saved || provenance != saved_provenance; }
  };

  EditedScans(const Sequence& sequence, std::filesystem::path dir, GridSpec spec, OccupancyFormat format);
  const std::filesystem::path& folder() const { return dir_; }
  // Edits go to another folder from now on (Save As); the grids stay.
  void move_to(std::filesystem::path dir) { dir_ = std::move(dir); }
  const Sequence& sequence() const { return sequence_; }
  const GridSpec& spec() const { return spec_; }

  // The scan's state, read from the folder on first use; throws DataError when its file cannot be read.
  Scan& scan(size_t index);
  bool has_file(size_t index) const;
  // The pipeline's grid (NNNNNN.auto.npy once saved, else the grid as last saved).
  OccupancyGrid automatic_grid(size_t index);

  // Applies (or reverts) an edit; the changed voxels take `provenance` (one per change).
  void apply(size_t index, const VoxelEdit& edit, const std::vector<uint8_t>& provenance, bool forward);

  bool dirty() const;
  std::vector<size_t> dirty_scans() const;
  // Writes every dirty scan (edited_labels.h: atomic, automatic grid kept on first save).
  void save();
  // Journals of the dirty scans written, those of clean scans removed. Throws on a write that fails.
  void write_journals();
  // Scans with a journal in the folder (left by a studio that did not save).
  std::vector<size_t> journaled_scans() const;
  void remove_journals();

 private:
  const Sequence& sequence_;
  std::filesystem::path dir_;
  GridSpec spec_;
  OccupancyFormat format_;
  std::map<size_t, std::unique_ptr<Scan>> scans_;
};

}  // namespace wildocc
