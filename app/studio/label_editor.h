#pragma once
// The studio's label editing state: the edited grids of the scans touched so
// far (each beside the grid last saved), one QUndoStack over all of them, the
// crash journal written a few seconds after each change, saving, restoring
// after a crash, and carrying an edit to the rest of the window. The grids
// and their files are core's (core/editing/edited_scans.h), the voxel work
// too; this class keeps it undoable and safe.
//
// It owns the order of everything that touches the folder's files, so the
// window only asks:
// - Opening: resume() restores the undo history saved with the grids first
//   (its steps lead to the saved grids), then the crash journals on top (they
//   were made after that save), as one more undo step; a journal nobody was
//   asked about stays on disk for the next open.
// - A brush stroke in progress ends (as its own undo step) before an undo, a
//   redo, a save or a Save As: none of them ever sees half a stroke.
// - save() marks a scan saved once its files are on disk; save_as() marks
//   nothing saved until every file of the new folder is written, and only
//   then moves editing there and drops the old folder's journals of those
//   edits. A failure leaves every unsaved edit here, dirty, in the old folder.
// - Several labellers on one folder (open(..., shared)): every change of a
//   scan (an edit, a stroke, an undo, a redo, a restored journal) first takes
//   that scan's lock (core/editing/scan_locks.h); a scan another labeller
//   holds refuses it with the holder's name (ScanHeld), and one saved by
//   someone else since it was shown is shown again as saved (the edit made
//   on the old grid is refused, and undo steps on it are dropped).
#include <QObject>
#include <QString>
#include <QStringList>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <set>

#include "core/editing/edit_history.h"
#include "core/editing/edited_labels.h"
#include "core/editing/edited_scans.h"
#include "core/editing/voxel_edit.h"
#include "core/formats/occupancy_io.h"
#include "core/grid/grid_spec.h"
#include "core/grid/occupancy_grid.h"

class QUndoStack;
class QTimer;

namespace wildocc {

class Sequence;

class LabelEditor : public QObject {
  Q_OBJECT
 public:
  explicit LabelEditor(QObject* parent = nullptr);
  ~LabelEditor() override;

  // Edits of a labels folder of `sequence`; forgets the previous folder's
  // state (the caller asks to save first).
  // `format`: how the folder's files are read and saved (its grid.yaml's, or --labels-format).
  // `shared`: the folder is held shared (the studio's way): scans are locked one by one.
  void open(const Sequence& sequence, const std::filesystem::path& labels_dir, const GridSpec& spec,
            OccupancyFormat format = OccupancyFormat::WildOcc, bool shared = false);
  // The name in this editor's scan locks (the reviewer's, review_user() by default).
  void set_user(const std::string& user) { user_ = user; }
  // Another labeller holding the scan, if any.
  std::optional<ScanLockHolder> other_holder(size_t scan) const;
  // Shows a clean scan as it is on disk now (another labeller may have saved
  // it); true when it changed. Undo steps on the old grid are dropped.
  bool refresh(size_t scan);
  void close();
  bool is_open() const { return dir_.has_value(); }
  const std::optional<std::filesystem::path>& folder() const { return dir_; }

  // The grid of a scan as edited so far (loaded from disk on first use).
  // Throws DataError when the scan's file cannot be read.
  const OccupancyGrid& grid(size_t scan);
  const std::vector<uint8_t>& provenance(size_t scan);
  // The pipeline's grid (NNNNNN.auto.npy once saved, else the file as opened).
  OccupancyGrid automatic_grid(size_t scan);
  bool has_file(size_t scan) const;

  // One undo step changing one or more scans (empty edits are dropped); the
  // changed voxels take `provenance` (edited_labels.h: kManualEdit, or
  // kAcceptedPrediction when the label came from OFFOcc). Returns false when nothing changes.
  bool apply(std::map<size_t, VoxelEdit> edits, const QString& text, uint8_t provenance = kManualEdit);
  // A brush stroke: dabs change the grid at once and become one undo step at end_stroke.
  void begin_stroke(size_t scan, uint8_t provenance = kManualEdit);
  void stroke_dab(const VoxelEdit& dab);
  void end_stroke(const QString& text);
  bool stroking() const { return stroke_.has_value(); }
  // Undo and redo, after ending a stroke in progress (the Edit menu's actions call these).
  void undo();
  void redo();
  // Undoes or redoes step by step to the stack's `index` (the Undo history
  // dock's click), each step taking its scans' locks; stops at a refusal.
  void go_to(int index);

  // The newest undo step that changed only `scan`, for "apply to window".
  std::optional<VoxelEdit> last_edit_of(size_t scan) const;
  struct Preview {
    std::map<size_t, VoxelEdit> edits;
    size_t voxels = 0;
  };
  // The last edit of `scan` carried to every other scan of [first, last).
  Preview preview_propagation(size_t scan, size_t first, size_t last, const EditRules& rules);

  QUndoStack* undo_stack() const { return undo_; }
  bool dirty() const;
  std::vector<size_t> dirty_scans() const;
  // Lets go of the scans without unsaved edits but the `keep` used last
  // (EditedScans::release_clean); the undo history keeps working (its steps
  // are deltas, and a scan released reads back from its files). Not during
  // a stroke.
  void release_unused(size_t keep);
  size_t held_scans() const;
  // Writes every dirty scan (atomic; the automatic grid kept on first save),
  // then the undo history (core/editing/edit_history.h). On failure the files
  // not yet written are the old ones and every edit stays here (dirty).
  void save();
  // Copies the folder's files (grids, side files, grid.yaml; not the journal)
  // into `folder`, writes every dirty scan there, and edits there from now on.
  // Returns the number of scans in the new folder. Throws when `folder` is
  // not empty or cannot be written; the open folder and every edit are then
  // as they were (EditedScans::save_as).
  size_t save_as(const std::filesystem::path& folder);

  // What resume() did, for the user.
  struct Resumed {
    QString history;      // steps restored, or why not; empty when the folder had none
    size_t pending = 0;   // scans with a crash journal
    size_t restored = 0;  // voxels the journals changed (0 when not restored)
    QStringList skipped;  // journals that could not be applied, and why
  };
  // What to do with the crash journals of `scans` scans: restore them
  // (true), discard them (false), or leave them on disk (nullopt).
  using RecoveryChoice = std::function<std::optional<bool>(size_t scans)>;
  // Right after open(): the history, then the journals (see the header's top).
  // Without `choose` the journals stay on disk.
  Resumed resume(const RecoveryChoice& choose = {});
  // The journal half of resume(), for a window that asks once it is shown:
  // call after resume() without a choice.
  void resume_journals(const RecoveryChoice& choose, Resumed& resumed);
  // Writes the journals now (the timer does it a few seconds after a change).
  void write_journals();

  // Scans with a journal left by a studio that did not save (a crash).
  std::vector<size_t> pending_recovery() const;
  // Applies the journals as one undoable step; returns how many voxels changed.
  // A journal whose saved grid changed since is skipped and reported in `skipped`.
  size_t restore(QStringList* skipped = nullptr);
  void discard_recovery();

 signals:
  void changed(size_t scan);
  void dirty_changed(bool dirty);
  // A stroke became an undo step (or was dropped as empty): the view leaves its stroke mode.
  void stroke_ended();
  // The crash journal could not be written (read-only or full disk, a shared
  // mount): emitted once per failing streak. The edits stay in memory and the
  // journal is tried again; `message` names the file and the reason.
  void journal_failed(const QString& message);
  // About the scans' locks, for the user: a stale holder's lock taken over
  // (a killed studio, a dead host), or ours lost while this studio was away
  // longer than the timeout (its edits stay in memory; Save refuses them).
  void lock_notice(const QString& message);

 private:
  EditedScans::Scan& state(size_t scan);
  void claim(size_t scan);
  void claim_parts_of(int command_index);
  void drop_history_of(size_t scan);
  void heartbeat();
  EditHistory merged_history(EditHistory ours) const;
  void schedule_journal();
  friend class EditCommand;
  void apply_edit(size_t scan, const VoxelEdit& edit, const std::vector<uint8_t>& provenance_after,
                  bool forward);
  void write_history();
  void end_stroke_in_progress();
  QString restore_history();

  const Sequence* sequence_ = nullptr;
  std::optional<std::filesystem::path> dir_;
  GridSpec spec_;
  OccupancyFormat format_ = OccupancyFormat::WildOcc;
  std::unique_ptr<EditedScans> store_;  // the grids; core/editing/edited_scans.h
  QUndoStack* undo_ = nullptr;
  QTimer* journal_timer_ = nullptr;
  QTimer* heartbeat_timer_ = nullptr;
  std::string user_;
  std::set<uint32_t> claimed_frames_;  // frames this editor changed since open: its share of history.bin
  bool journal_failing_ = false;
  struct Stroke {
    size_t scan;
    VoxelEdit edit;
  };
  std::optional<Stroke> stroke_;
  void push_stroke(Stroke stroke, const QString& text);
  std::vector<uint8_t> stroke_provenance_;  // the scan's provenance when the stroke began
  uint8_t stroke_source_ = kManualEdit;     // the provenance the stroke's voxels take
};

}  // namespace wildocc
