#include "core/editing/edited_scans.h"

#include <algorithm>

#include "core/common/atomic_file.h"
#include "core/common/error.h"
#include "core/editing/edited_labels.h"
#include "core/rellis/sequence.h"

namespace wildocc {
namespace fs = std::filesystem;

EditedScans::EditedScans(const Sequence& sequence, fs::path dir, GridSpec spec, OccupancyFormat format)
    : sequence_(sequence), dir_(std::move(dir)), spec_(std::move(spec)), format_(format) {}

bool EditedScans::has_file(size_t index) const {
  return index < sequence_.size() && fs::exists(edited_path(dir_, sequence_.frame(index)));
}

std::string EditedScans::stamp_of(size_t index) const {
  const uint32_t frame = sequence_.frame(index);
  std::string stamp;
  for (const fs::path& file : {edited_path(dir_, frame), provenance_path(dir_, frame)}) {
    std::error_code ec;
    const auto size = fs::file_size(file, ec);
    const auto time = ec ? fs::file_time_type{} : fs::last_write_time(file, ec);
    stamp += ec ? std::string("-;") : std::to_string(size) + "@" + std::to_string(time.time_since_epoch().count()) + ";";
  }
  return stamp;
}

std::unique_ptr<EditedScans::Scan> EditedScans::read_scan(size_t index) const {
  auto s = std::make_unique<Scan>();
  const uint32_t frame = sequence_.frame(index);
  const fs::path file = edited_path(dir_, frame);
  s->stamp = stamp_of(index);  // before reading: a save racing the read shows as a change next time
  s->saved = fs::exists(file) ? read_occupancy(file, format_, spec_, sequence_.ontology())
                              : OccupancyGrid(spec_.dims);
  s->saved_provenance = read_provenance(dir_, frame, s->saved.size());
  s->current = s->saved;
  s->provenance = s->saved_provenance;
  return s;
}

EditedScans::Scan& EditedScans::scan(size_t index) {
  if (index >= sequence_.size()) throw Error("scan " + std::to_string(index) + " is not in the sequence");
  last_use_[index] = ++uses_;
  if (const auto found = scans_.find(index); found != scans_.end()) return *found->second;
  auto s = read_scan(index);  // read whole before it enters: a read that throws leaves no entry
  return *scans_.emplace(index, std::move(s)).first->second;
}

void EditedScans::share_with_labellers(const std::string& user, const std::string& program) {
  lock_user_ = user;
  lock_program_ = program;
  locks_ = std::make_unique<ScanLocks>(dir_, user, program);
}

bool EditedScans::refresh(size_t index) {
  const auto found = scans_.find(index);
  if (found == scans_.end() || found->second->dirty() || journaled_.count(index)) return false;
  if (stamp_of(index) == found->second->stamp) return false;
  auto fresh = read_scan(index);
  const bool changed = fresh->saved != found->second->saved || fresh->saved_provenance != found->second->saved_provenance;
  found->second = std::move(fresh);
  return changed;
}

bool EditedScans::claim(size_t index, std::optional<ScanLockHolder>* taken_over) {
  if (!locks_) return false;
  const uint32_t frame = sequence_.frame(index);
  if (locks_->holds(frame)) return false;
  const ScanLocks::Claim c = locks_->claim(frame);
  if (!c.held) throw ScanHeld(locks_->lock_path(frame), frame, *c.other);
  if (taken_over) *taken_over = c.taken_over;
  return refresh(index);  // held now: nobody can save it between this read and our save
}

void EditedScans::release_clean_locks() {
  if (!locks_) return;
  for (uint32_t frame : locks_->held()) {
    const auto index = sequence_.index_of_frame(frame);
    const auto found = index ? scans_.find(*index) : scans_.end();
    const bool clean = found == scans_.end() || !found->second->dirty();
    if (clean && !(index && journaled_.count(*index))) locks_->release(frame);
  }
}

std::optional<ScanLockHolder> EditedScans::other_holder(size_t index) const {
  if (!locks_ || index >= sequence_.size()) return std::nullopt;
  return locks_->other_holder(sequence_.frame(index));
}

OccupancyGrid EditedScans::automatic_grid(size_t index) {
  const fs::path original = automatic_path(dir_, sequence_.frame(index));
  if (fs::exists(original)) return read_occupancy(original, format_, spec_, sequence_.ontology());
  return scan(index).saved;
}

void EditedScans::apply(size_t index, const VoxelEdit& edit, const std::vector<uint8_t>& provenance,
                        bool forward) {
  Scan& s = scan(index);
  if (forward)
    edit.apply(s.current);
  else
    edit.revert(s.current);
  for (size_t n = 0; n < edit.changes.size(); ++n) s.provenance[edit.changes[n].index] = provenance[n];
}

bool EditedScans::dirty() const {
  return std::any_of(scans_.begin(), scans_.end(), [](const auto& s) { return s.second->dirty(); });
}

std::vector<size_t> EditedScans::dirty_scans() const {
  std::vector<size_t> out;
  for (const auto& [index, s] : scans_)
    if (s->dirty()) out.push_back(index);
  return out;
}

size_t EditedScans::release_clean(size_t keep) {
  // The scans that may go, most recently used first.
  std::vector<std::pair<uint64_t, size_t>> clean;
  for (const auto& [index, s] : scans_)
    if (!s->dirty() && !journaled_.count(index)) clean.emplace_back(last_use_[index], index);
  if (clean.size() <= keep) return 0;
  std::sort(clean.begin(), clean.end(), std::greater<>());
  for (size_t n = keep; n < clean.size(); ++n) {
    scans_.erase(clean[n].second);
    last_use_.erase(clean[n].second);
  }
  return clean.size() - keep;
}

void EditedScans::save() {
  const std::vector<size_t> dirty = dirty_scans();
  if (locks_)  // nothing written unless every scan is still ours: a lock taken over means another's edits
    for (size_t index : dirty)
      if (!locks_->still_ours(sequence_.frame(index)))
        throw DataError(locks_->lock_path(sequence_.frame(index)),
                        "scan " + std::to_string(sequence_.frame(index)) +
                            ": its lock was taken over by another labeller (this studio was away longer than " +
                            std::to_string(ScanLocks::stale_after_seconds()) +
                            " s); nothing was saved, and your edits stay here: Save labels as… keeps them");
  for (size_t index : dirty) {
    Scan& s = *scans_[index];
    save_edited_scan(dir_, sequence_.frame(index), spec_, s.current, s.provenance, format_);
    s.saved = s.current;  // only once its files are on disk: a failure leaves it dirty
    s.saved_provenance = s.provenance;
    s.stamp = stamp_of(index);
    journaled_.erase(index);  // save_edited_scan removed it
  }
  release_clean_locks();
}

void EditedScans::write_journals() {
  for (const auto& [index, s] : scans_) {
    const fs::path file = journal_path(dir_, sequence_.frame(index));
    if (s->dirty()) {
      write_journal(file, s->saved, s->current, s->saved_provenance, s->provenance);
      journaled_.insert(index);
    } else if (journaled_.erase(index)) {  // ours, and its edits are saved or undone
      std::error_code ignored;
      fs::remove(file, ignored);
    }
  }
  release_clean_locks();
}

std::vector<size_t> EditedScans::journaled_scans() const {
  std::vector<size_t> out;
  for (uint32_t frame : journaled_frames(dir_))
    if (auto index = sequence_.index_of_frame(frame); index && !other_holder(*index)) out.push_back(*index);
  return out;
}

void EditedScans::remove_journals() {
  for (size_t index : journaled_scans()) {
    std::error_code ignored;
    fs::remove(journal_path(dir_, sequence_.frame(index)), ignored);
  }
  journaled_.clear();
  release_clean_locks();
}

namespace {
bool holds_data(const fs::path& folder) {
  if (!fs::exists(folder)) return false;
  return std::any_of(fs::directory_iterator(folder), fs::directory_iterator(),
                     [](const fs::directory_entry& e) { return e.path().filename() != ".wildocc"; });
}

// Grids, side files, grid.yaml, the manifest: every plain file not the studio's own (.journal, .wildocc).
bool copied_by_save_as(const fs::directory_entry& entry) {
  return entry.is_regular_file() && !entry.path().filename().string().starts_with('.');
}
}  // namespace

size_t EditedScans::save_as(const fs::path& folder) {
  if (holds_data(folder)) throw Error(folder.string() + ": not empty; choose an empty or new folder");
  fs::create_directories(folder);
  for (const auto& entry : fs::directory_iterator(dir_))
    if (copied_by_save_as(entry))
      write_file_atomically(folder / entry.path().filename(),
                            read_file(entry.path()));  // synced, unlike copy_file
  const std::vector<size_t> dirty = dirty_scans();
  for (size_t index : dirty) {
    const Scan& s = *scans_.at(index);
    save_edited_scan(folder, sequence_.frame(index), spec_, s.current, s.provenance, format_);
  }
  // Every file is on disk in `folder`: from here on nothing can fail.
  for (size_t index : dirty) {
    Scan& s = *scans_.at(index);
    s.saved = s.current;
    s.saved_provenance = s.provenance;
  }
  // The old folder's journals of these edits (ours, and any restored crash journal) would offer them again
  // there.
  journaled_.insert(dirty.begin(), dirty.end());
  for (size_t index : journaled_) {
    std::error_code ignored;
    fs::remove(journal_path(dir_, sequence_.frame(index)), ignored);
  }
  journaled_.clear();
  dir_ = folder;
  if (locks_) share_with_labellers(lock_user_, lock_program_);  // the old folder's locks go with the old object
  for (auto& [index, s] : scans_) s->stamp = stamp_of(index);
  size_t scans = 0;
  for (size_t index = 0; index < sequence_.size(); ++index) scans += has_file(index);
  return scans;
}

}  // namespace wildocc
