#pragma once
// The edited grids of a labels folder, without any GUI: per scan touched so
// far, the grid last saved and the grid as edited (each with its provenance),
// loaded from the folder on first use; applying and reverting voxel edits;
// which scans are dirty; saving them, in place or into another folder; their
// crash journals. The studio's LabelEditor adds the undo stack and the
// journal timer on top.
//
// Its rules, which no caller has to remember:
// - A scan enters only once its files were read: a scan that fails to read
//   throws from scan() and leaves nothing behind (no half-made entry that
//   dirty(), save() or the journal would then trip over).
// - save() marks a scan saved once its own files are on disk in this folder.
// - save_as() marks nothing saved until every file of the new folder is on
//   disk: a failure part-way leaves every edit dirty here, in the old folder.
// - The journal removes only the journals it wrote itself: a crash journal
//   left by an earlier studio stays until it is restored or discarded.
// - Only scans with unsaved edits must stay: release_clean() lets go of the
//   others but the most recently used (a viewed scan, or one edited and then
//   saved or undone, reads back from its files, the same grid), so memory
//   follows what is edited, not how many scans were viewed (issue 38).
#include <filesystem>
#include <map>
#include <memory>
#include <set>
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
  // Lets go of every scan without unsaved edits (and without a journal of
  // ours still on disk) but the `keep` used last; returns how many went.
  // References from scan() to the scans released are then invalid.
  size_t release_clean(size_t keep);
  size_t held() const { return scans_.size(); }
  // Writes every dirty scan (edited_labels.h: atomic, automatic grid kept on first save).
  void save();
  // Copies every file of the folder (grids, side files, grid.yaml; not the
  // journal nor .wildocc) into `folder`, each written atomically, then writes
  // every dirty scan there; only then are the scans saved, the old folder's
  // journals (edits now saved elsewhere) removed, and `folder` the one edited.
  // Returns how many scans the new folder holds. Throws when `folder` is not
  // empty (but for .wildocc) or a write fails; this object is then unchanged.
  size_t save_as(const std::filesystem::path& folder);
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
  std::map<size_t, uint64_t> last_use_;  // a counter of scan() calls at each scan's last
  uint64_t uses_ = 0;
  std::set<size_t> journaled_;  // scans whose journal this object wrote
};

}  // namespace wildocc
