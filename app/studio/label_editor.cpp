#include "app/studio/label_editor.h"

#include <QTimer>
#include <QUndoCommand>
#include <QUndoStack>
#include <algorithm>

#include "app/studio/counted.h"
#include "core/common/error.h"
#include "core/editing/edit_history.h"
#include "core/editing/edited_labels.h"
#include "core/editing/edited_scans.h"
#include "core/editing/propagation.h"
#include "core/editing/review_progress.h"
#include "core/editing/scan_locks.h"
#include "core/formats/occupancy_io.h"
#include "core/rellis/sequence.h"

namespace wildocc {
namespace fs = std::filesystem;

namespace {
constexpr int kJournalDelayMs = 2000;  // "every few seconds of editing"
}

// One undo step: per scan, the voxel deltas and each voxel's provenance
// before and after.
class EditCommand : public QUndoCommand {
 public:
  struct Part {
    size_t scan;
    VoxelEdit edit;
    std::vector<uint8_t> provenance_before, provenance_after;
  };
  EditCommand(LabelEditor& editor, std::vector<Part> parts, const QString& text, bool applied)
      : editor_(editor), parts_(std::move(parts)), skip_first_redo_(applied) {
    setText(text);
  }
  void redo() override {
    if (skip_first_redo_) {
      skip_first_redo_ = false;
      return;
    }
    for (const Part& p : parts_) editor_.apply_edit(p.scan, p.edit, p.provenance_after, true);
  }
  void undo() override {
    for (auto p = parts_.rbegin(); p != parts_.rend(); ++p)
      editor_.apply_edit(p->scan, p->edit, p->provenance_before, false);
  }
  const std::vector<Part>& parts() const { return parts_; }

 private:
  LabelEditor& editor_;
  std::vector<Part> parts_;
  bool skip_first_redo_;
};

LabelEditor::LabelEditor(QObject* parent) : QObject(parent) {
  undo_ = new QUndoStack(this);
  journal_timer_ = new QTimer(this);
  journal_timer_->setSingleShot(true);
  journal_timer_->setInterval(kJournalDelayMs);
  connect(journal_timer_, &QTimer::timeout, this, &LabelEditor::write_journals);
  connect(undo_, &QUndoStack::cleanChanged, this, [this] { emit dirty_changed(dirty()); });
  heartbeat_timer_ = new QTimer(this);
  heartbeat_timer_->setInterval(ScanLocks::kHeartbeatSeconds * 1000);
  connect(heartbeat_timer_, &QTimer::timeout, this, &LabelEditor::heartbeat);
  user_ = review_user();
}

LabelEditor::~LabelEditor() = default;

void LabelEditor::open(const Sequence& sequence, const fs::path& labels_dir, const GridSpec& spec,
                       OccupancyFormat format, bool shared) {
  format_ = format;
  close();
  sequence_ = &sequence;
  dir_ = labels_dir;
  spec_ = spec;
  store_ = std::make_unique<EditedScans>(sequence, labels_dir, spec, format);
  if (shared) {
    store_->share_with_labellers(user_, "wildocc-studio");
    heartbeat_timer_->start();
  }
}

void LabelEditor::close() {
  journal_timer_->stop();
  heartbeat_timer_->stop();
  undo_->clear();
  claimed_frames_.clear();
  store_.reset();  // its scan locks go with it
  stroke_.reset();
  dir_.reset();
  sequence_ = nullptr;
}

bool LabelEditor::has_file(size_t scan) const {
  return store_ && store_->has_file(scan);
}

EditedScans::Scan& LabelEditor::state(size_t scan) {
  if (!store_) throw Error("no labels folder is open for editing");
  return store_->scan(scan);
}

const OccupancyGrid& LabelEditor::grid(size_t scan) {
  return state(scan).current;
}
const std::vector<uint8_t>& LabelEditor::provenance(size_t scan) {
  return state(scan).provenance;
}

OccupancyGrid LabelEditor::automatic_grid(size_t scan) {
  if (!store_) throw Error("no labels folder is open for editing");
  return store_->automatic_grid(scan);
}

void LabelEditor::apply_edit(size_t scan, const VoxelEdit& edit, const std::vector<uint8_t>& provenance,
                             bool forward) {
  state(scan);
  store_->apply(scan, edit, provenance, forward);
  schedule_journal();
  emit changed(scan);
}

// Takes the scan's lock before it changes. A scan someone else saved since it
// was read here was just read again: the edit in hand was made on the old
// grid, so it is refused, and the undo steps made on that grid go.
void LabelEditor::claim(size_t scan) {
  if (!store_) throw Error("no labels folder is open for editing");
  if (!store_->shared()) return;
  std::optional<ScanLockHolder> stale;
  const bool reread = store_->claim(scan, &stale);  // throws ScanHeld naming the holder
  claimed_frames_.insert(sequence_->frame(scan));
  if (stale)
    emit lock_notice(tr("scan %1 was held by %2, who is gone (process ended, or silent over %3 s): taken over")
                         .arg(sequence_->frame(scan))
                         .arg(QString::fromStdString(stale->describe()))
                         .arg(ScanLocks::stale_after_seconds()));
  if (!reread) return;
  drop_history_of(scan);
  emit changed(scan);
  throw Error(tr("scan %1 was saved by another labeller since it was shown here: it shows their labels now; "
                 "look again and redo the edit")
                  .arg(sequence_->frame(scan))
                  .toStdString());
}

void LabelEditor::drop_history_of(size_t scan) {
  for (int n = 0; n < undo_->count(); ++n) {
    const auto* command = dynamic_cast<const EditCommand*>(undo_->command(n));
    if (!command) continue;
    for (const auto& p : command->parts())
      if (p.scan == scan) {
        undo_->clear();  // QUndoStack cannot drop one step; the edits themselves stay (dirty() is the grids')
        emit dirty_changed(dirty());
        return;
      }
  }
}

void LabelEditor::claim_parts_of(int command_index) {
  if (command_index < 0 || command_index >= undo_->count()) return;
  if (const auto* command = dynamic_cast<const EditCommand*>(undo_->command(command_index)))
    for (const auto& p : command->parts()) claim(p.scan);
}

bool LabelEditor::refresh(size_t scan) {
  if (!store_ || !store_->refresh(scan)) return false;
  drop_history_of(scan);
  emit changed(scan);
  return true;
}

std::optional<ScanLockHolder> LabelEditor::other_holder(size_t scan) const {
  return store_ ? store_->other_holder(scan) : std::nullopt;
}

// A timer slot: nothing escapes it.
void LabelEditor::heartbeat() {
  if (!store_ || !store_->locks()) return;
  try {
    store_->release_clean_locks();
    for (uint32_t frame : store_->locks()->heartbeat())
      emit lock_notice(tr("scan %1: its lock was taken over by another labeller while this studio was away; "
                             "your edits of it stay here, and File › Save labels as… keeps them")
                              .arg(frame));
  } catch (const std::exception& e) {
    emit journal_failed(QString::fromStdString(e.what()));
  }
}

bool LabelEditor::apply(std::map<size_t, VoxelEdit> edits, const QString& text, uint8_t provenance) {
  try {
    for (const auto& [scan, edit] : edits)
      if (!edit.empty()) claim(scan);
  } catch (...) {
    if (store_) store_->release_clean_locks();  // the scans claimed before the refusal stay unchanged
    throw;
  }
  std::vector<EditCommand::Part> parts;
  for (auto& [scan, edit] : edits) {
    if (edit.empty()) continue;
    const EditedScans::Scan& s = state(scan);
    EditCommand::Part part{scan, std::move(edit), {}, {}};
    for (const auto& c : part.edit.changes) part.provenance_before.push_back(s.provenance[c.index]);
    part.provenance_after.assign(part.edit.size(), provenance);
    parts.push_back(std::move(part));
  }
  if (parts.empty()) return false;
  undo_->push(new EditCommand(*this, std::move(parts), text, false));
  emit dirty_changed(dirty());
  return true;
}

void LabelEditor::begin_stroke(size_t scan, uint8_t provenance) {
  state(scan);
  claim(scan);
  stroke_ = Stroke{scan, {}};
  stroke_source_ = provenance;
  stroke_provenance_ = state(scan).provenance;
}

void LabelEditor::stroke_dab(const VoxelEdit& dab) {
  if (!stroke_ || dab.empty()) return;
  EditedScans::Scan& s = state(stroke_->scan);
  dab.apply(s.current);
  for (const auto& c : dab.changes) s.provenance[c.index] = stroke_source_;
  stroke_->edit.merge(dab);
  emit changed(stroke_->scan);
}

void LabelEditor::end_stroke(const QString& text) {
  if (!stroke_) return;
  Stroke stroke = std::move(*stroke_);
  stroke_.reset();
  try {
    push_stroke(std::move(stroke), text);
  } catch (...) {
    emit stroke_ended();  // the view leaves its stroke mode whatever happened
    throw;
  }
  emit stroke_ended();
}

// The ended stroke as one undo step (none when it changed nothing).
void LabelEditor::push_stroke(Stroke stroke, const QString& text) {
  EditedScans::Scan& s = state(stroke.scan);
  // merge() dropped voxels the stroke changed and changed back: their provenance returns too.
  std::vector<uint8_t> kept(s.provenance.size(), 0);
  for (const auto& c : stroke.edit.changes) kept[c.index] = 1;
  for (size_t v = 0; v < s.provenance.size(); ++v)
    if (!kept[v]) s.provenance[v] = stroke_provenance_[v];
  if (stroke.edit.empty()) return;
  EditCommand::Part part{stroke.scan, std::move(stroke.edit), {}, {}};
  for (const auto& c : part.edit.changes) part.provenance_before.push_back(stroke_provenance_[c.index]);
  part.provenance_after.assign(part.edit.size(), stroke_source_);
  std::vector<EditCommand::Part> parts;
  parts.push_back(std::move(part));
  undo_->push(new EditCommand(*this, std::move(parts), text, true));
  schedule_journal();
  emit dirty_changed(dirty());
}

void LabelEditor::end_stroke_in_progress() {
  if (stroking()) end_stroke(tr("Brush"));
}

void LabelEditor::undo() {
  end_stroke_in_progress();  // the stroke is the newest step: undo takes it back whole
  claim_parts_of(undo_->index() - 1);
  undo_->undo();
}

void LabelEditor::redo() {
  end_stroke_in_progress();  // a new step clears the redo tail, as after any edit
  claim_parts_of(undo_->index());
  undo_->redo();
}

void LabelEditor::go_to(int index) {
  end_stroke_in_progress();
  while (undo_->index() > index && undo_->canUndo()) undo();
  while (undo_->index() < index && undo_->canRedo()) redo();
}

std::optional<VoxelEdit> LabelEditor::last_edit_of(size_t scan) const {
  for (int n = undo_->index() - 1; n >= 0; --n) {
    const auto* command = dynamic_cast<const EditCommand*>(undo_->command(n));
    if (!command) continue;
    if (command->parts().size() == 1 && command->parts()[0].scan == scan) return command->parts()[0].edit;
    return std::nullopt;  // the newest step is not a one-scan edit of this scan
  }
  return std::nullopt;
}

LabelEditor::Preview LabelEditor::preview_propagation(size_t scan, size_t first, size_t last,
                                                      const EditRules& rules) {
  Preview preview;
  const auto edit = last_edit_of(scan);
  if (!edit || !sequence_) return preview;
  const auto world_from_ego = [&](size_t i) { return sequence_->poses()[i] * spec_.sensor_to_ego.inverse(); };
  for (size_t other = first; other < std::min(last, sequence_->size()); ++other) {
    if (other == scan || !has_file(other)) continue;
    VoxelEdit carried =
        carry_edit(*edit, spec_, world_from_ego(scan), world_from_ego(other), grid(other), rules);
    if (carried.empty()) continue;
    preview.voxels += carried.size();
    preview.edits[other] = std::move(carried);
  }
  return preview;
}

void LabelEditor::release_unused(size_t keep) {
  if (store_ && !stroke_) store_->release_clean(keep);
}

size_t LabelEditor::held_scans() const { return store_ ? store_->held() : 0; }

bool LabelEditor::dirty() const {
  return store_ && store_->dirty();
}

std::vector<size_t> LabelEditor::dirty_scans() const {
  return store_ ? store_->dirty_scans() : std::vector<size_t>{};
}

void LabelEditor::save() {
  if (!store_) return;
  end_stroke_in_progress();  // a save never holds half a stroke
  store_->save();
  undo_->setClean();
  emit dirty_changed(false);
  write_history();
}

// The applied steps (the redo tail is not kept: the saved grids are where
// the applied ones lead). A failure is not a failed save: the grids are on disk.
void LabelEditor::write_history() {
  EditHistory history;
  for (int n = 0; n < undo_->index(); ++n) {
    const auto* command = dynamic_cast<const EditCommand*>(undo_->command(n));
    if (!command) continue;
    EditStep step{command->text().toStdString(), {}};
    for (const auto& p : command->parts()) {
      const uint32_t frame = sequence_->frame(p.scan);
      step.parts.push_back({frame, p.edit, p.provenance_before, p.provenance_after});
      history.saved_hash[frame] = grid_hash(state(p.scan).saved);
    }
    history.steps.push_back(std::move(step));
  }
  try {
    if (store_->shared())
      store_->locks()->under_guard(
          [&] { write_edit_history(edit_history_path(*dir_), merged_history(std::move(history))); });
    else
      write_edit_history(edit_history_path(*dir_), history);
  } catch (const std::exception& e) {
    emit journal_failed(QString::fromStdString(e.what()));
  }
}

// history.bin shared by several labellers: this editor's steps for the scans
// it changed, everyone else's (as on disk now) for the rest. Best effort: a
// history that no longer matches the saved grids is not restored at the next
// open (restore_history), and no label depends on it.
EditHistory LabelEditor::merged_history(EditHistory ours) const {
  EditHistory disk;
  try {
    disk = read_edit_history(edit_history_path(*dir_), spec_.voxel_count());
  } catch (const std::exception&) {  // none yet, or unreadable: ours alone
  }
  const auto touches_ours = [&](const EditStep& step) {
    return std::any_of(step.parts.begin(), step.parts.end(),
                       [&](const EditStep::Part& p) { return claimed_frames_.count(p.frame) > 0; });
  };
  EditHistory merged;
  for (EditStep& step : disk.steps)
    if (!touches_ours(step)) {
      for (const auto& p : step.parts)
        if (disk.saved_hash.count(p.frame)) merged.saved_hash[p.frame] = disk.saved_hash[p.frame];
      merged.steps.push_back(std::move(step));
    }
  for (EditStep& step : ours.steps)
    if (touches_ours(step)) {
      for (const auto& p : step.parts) merged.saved_hash[p.frame] = ours.saved_hash[p.frame];
      merged.steps.push_back(std::move(step));
    }
  return merged;
}

QString LabelEditor::restore_history() {
  if (!dir_ || !sequence_ || !fs::exists(edit_history_path(*dir_))) return {};
  try {
    const EditHistory history =
        read_edit_history(edit_history_path(*dir_), spec_.voxel_count());  // checksum, indices in the grid
    for (const auto& [frame, hash] : history.saved_hash) {
      const auto scan = sequence_->index_of_frame(frame);
      if (!scan || grid_hash(state(*scan).saved) != hash)
        return tr("undo history of this folder not restored: scan %1 changed since it was saved").arg(frame);
    }
    for (const EditStep& step : history.steps) {
      std::vector<EditCommand::Part> parts;
      for (const auto& p : step.parts)
        parts.push_back(
            {*sequence_->index_of_frame(p.frame), p.edit, p.provenance_before, p.provenance_after});
      undo_->push(new EditCommand(*this, std::move(parts), QString::fromStdString(step.text), true));
    }
    undo_->setClean();
    return history.steps.empty()
               ? QString()
               : tr("undo history restored: %1").arg(counted(history.steps.size(), tr("step"), tr("steps")));
  } catch (const std::exception& e) {
    return tr("undo history of this folder not restored: %1").arg(QString::fromStdString(e.what()));
  }
}

size_t LabelEditor::save_as(const fs::path& folder) {
  if (!dir_ || !sequence_) throw Error("no labels folder is open");
  end_stroke_in_progress();
  const size_t scans = store_->save_as(folder);  // throws with nothing changed here
  dir_ = folder;
  if (!store_->shared()) {  // a read-only folder's edits, now in a folder of ours: locked as any other
    store_->share_with_labellers(user_, "wildocc-studio");
    heartbeat_timer_->start();
  }
  for (int n = 0; n < undo_->count(); ++n)  // the new folder's history is all ours
    if (const auto* command = dynamic_cast<const EditCommand*>(undo_->command(n)))
      for (const auto& p : command->parts()) claimed_frames_.insert(sequence_->frame(p.scan));
  undo_->setClean();
  emit dirty_changed(false);
  write_history();
  return scans;
}

LabelEditor::Resumed LabelEditor::resume(const RecoveryChoice& choose) {
  Resumed resumed;
  resumed.history = restore_history();  // first: its steps end at the saved grids the journals start from
  if (choose)
    resume_journals(choose, resumed);
  else
    resumed.pending = pending_recovery().size();
  return resumed;
}

void LabelEditor::resume_journals(const RecoveryChoice& choose, Resumed& resumed) {
  resumed.pending = pending_recovery().size();
  if (resumed.pending == 0) return;
  const std::optional<bool> restore_them = choose(resumed.pending);
  if (!restore_them) return;  // left on disk for the next open
  if (*restore_them)
    resumed.restored = restore(&resumed.skipped);
  else
    discard_recovery();
}

void LabelEditor::schedule_journal() {
  if (!journal_timer_->isActive()) journal_timer_->start();
}

// A timer slot: nothing may escape it (an exception here used to end the
// studio and every unsaved edit with it).
void LabelEditor::write_journals() {
  if (!store_) return;
  try {
    store_->write_journals();
    journal_failing_ = false;
  } catch (const std::exception& e) {
    if (!journal_failing_) emit journal_failed(QString::fromStdString(e.what()));
    journal_failing_ = true;
    schedule_journal();  // keep trying: the disk may come back
  }
}

std::vector<size_t> LabelEditor::pending_recovery() const {
  return store_ ? store_->journaled_scans() : std::vector<size_t>{};
}

size_t LabelEditor::restore(QStringList* skipped) {
  std::vector<EditCommand::Part> parts;
  size_t voxels = 0;
  for (size_t scan : pending_recovery()) {
    const fs::path file = journal_path(*dir_, sequence_->frame(scan));
    try {
      claim(scan);  // a crash journal of a dead holder is taken over; a live holder's is refused
      EditedScans::Scan& s = state(scan);
      const Journal journal = read_journal(file, s.saved.size());
      if (journal.base_hash != grid_hash(s.saved)) {
        if (skipped)
          *skipped << QString::fromStdString(file.string() + ": the saved grid changed since; not applied");
        continue;
      }
      EditCommand::Part part{scan, {}, {}, {}};
      for (const auto& e : journal.entries) {
        part.edit.changes.push_back({e.voxel, s.current.labels()[e.voxel], e.label});
        part.provenance_before.push_back(s.provenance[e.voxel]);
        part.provenance_after.push_back(e.provenance);
      }
      voxels += part.edit.size();
      parts.push_back(std::move(part));
    } catch (const std::exception& e) {
      if (skipped) *skipped << QString::fromStdString(e.what());
    }
  }
  if (!parts.empty())
    undo_->push(new EditCommand(*this, std::move(parts), tr("Restore unsaved edits"), false));
  emit dirty_changed(dirty());
  return voxels;
}

void LabelEditor::discard_recovery() {
  if (store_) store_->remove_journals();
}

}  // namespace wildocc
