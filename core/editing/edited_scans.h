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
// - With several labellers on the folder (share_with_labellers), a scan is
//   changed only once its lock is ours (claim(): core/editing/scan_locks.h),
//   and the lock goes as soon as the scan is clean again and its journal is
//   gone; a scan another labeller saved meanwhile is read again first, so
//   nobody edits, and then saves over, a grid that is no longer on disk.
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/editing/scan_locks.h"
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
    std::string stamp;  // the files' size and time when read: tells a save by someone else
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

  // Several labellers at once: scans are locked one by one (claim), not the whole folder.
  void share_with_labellers(const std::string& user, const std::string& program);
  bool shared() const { return locks_ != nullptr; }
  ScanLocks* locks() const { return locks_.get(); }
  // Takes the scan's lock before it changes (nothing to do when not shared);
  // throws ScanHeld naming the holder. Returns true when the scan had to be
  // read again because someone else saved it since it was read here.
  // `taken_over`: set to the stale holder whose lock was taken, if any.
  bool claim(size_t index, std::optional<ScanLockHolder>* taken_over = nullptr);
  // Reads a clean scan again when its files changed on disk since; true when it did.
  bool refresh(size_t index);
  // Lets go of the locks of the scans that are clean and have no journal of ours.
  void release_clean_locks();
  // Who else holds the scan, if anyone.
  std::optional<ScanLockHolder> other_holder(size_t index) const;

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
  // Scans with a journal in the folder left by a studio that did not save
  // (a scan another live labeller holds is theirs, not left).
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
  std::unique_ptr<ScanLocks> locks_;
  std::string lock_user_, lock_program_;
  std::unique_ptr<Scan> read_scan(size_t index) const;
  std::string stamp_of(size_t index) const;
};

}  // namespace wildocc
