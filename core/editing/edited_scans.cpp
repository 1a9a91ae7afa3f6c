#include "core/editing/edited_scans.h"

#include <algorithm>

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

EditedScans::Scan& EditedScans::scan(size_t index) {
  if (index >= sequence_.size()) throw Error("scan " + std::to_string(index) + " is not in the sequence");
  auto& slot = scans_[index];
  if (!slot) {
    auto s = std::make_unique<Scan>();
    const uint32_t frame = sequence_.frame(index);
    const fs::path file = edited_path(dir_, frame);
    s->saved = fs::exists(file) ? read_occupancy(file, format_, spec_, sequence_.ontology())
                                : OccupancyGrid(spec_.dims);
    s->saved_provenance = read_provenance(dir_, frame, s->saved.size());
    s->current = s->saved;
    s->provenance = s->saved_provenance;
    slot = std::move(s);
  }
  return *slot;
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

void EditedScans::save() {
  for (size_t index : dirty_scans()) {
    Scan& s = *scans_[index];
    save_edited_scan(dir_, sequence_.frame(index), spec_, s.current, s.provenance, format_);
    s.saved = s.current;  // only once its files are on disk: a failure leaves it dirty
    s.saved_provenance = s.provenance;
  }
}

void EditedScans::write_journals() {
  for (const auto& [index, s] : scans_) {
    const fs::path file = journal_path(dir_, sequence_.frame(index));
    if (s->dirty()) {
      write_journal(file, s->saved, s->current, s->saved_provenance, s->provenance);
    } else {
      std::error_code ignored;
      fs::remove(file, ignored);
    }
  }
}

std::vector<size_t> EditedScans::journaled_scans() const {
  std::vector<size_t> out;
  for (uint32_t frame : journaled_frames(dir_))
    if (auto index = sequence_.index_of_frame(frame)) out.push_back(*index);
  return out;
}

void EditedScans::remove_journals() {
  for (size_t index : journaled_scans()) {
    std::error_code ignored;
    fs::remove(journal_path(dir_, sequence_.frame(index)), ignored);
  }
}

}  // namespace wildocc
