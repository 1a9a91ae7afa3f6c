#include "core/editing/review_merge.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <map>

#include "core/common/atomic_file.h"
#include "core/common/error.h"
#include "core/common/fnv1a.h"
#include "core/common/folder_lock.h"
#include "core/common/system_names.h"
#include "core/editing/edited_labels.h"
#include "core/editing/review_campaign.h"
#include "core/editing/review_progress.h"
#include "core/formats/labels_folder.h"
#include "core/ontology/ontology.h"
#include "core/rellis/layout.h"

namespace wildocc {
namespace fs = std::filesystem;

namespace {
constexpr const char* kBaseFormat = "wildocc-base-1";

// A labels folder and how its grid files read (its grid.yaml, else the defaults, as prelabel reads one).
struct Folder {
  fs::path dir;
  GridSpec spec;
  OccupancyFormat format = OccupancyFormat::WildOcc;
};

Folder open_folder(const fs::path& dir) {
  const LabelsFolder recorded = read_labels_folder(dir);
  return {dir, recorded.grid.value_or(GridSpec::paper_default()),
          recorded.format.value_or(OccupancyFormat::WildOcc)};
}

// A copy's files read on LABELS's grid would misplace every voxel if the grids differed.
void check_same_layout(const fs::path& labels, const fs::path& copy) {
  const LabelsFolder a = read_labels_folder(labels), b = read_labels_folder(copy);
  const bool same_grid =
      a.grid.has_value() == b.grid.has_value() && (!a.grid || a.grid->same_geometry(*b.grid));
  if (a.format != b.format || !same_grid)
    throw DataError(copy / kLabelsFolderFile, "records another grid or format than " +
                                                  (labels / kLabelsFolderFile).string() +
                                                  ": not a copy of that folder");
}

// What the merge compares: the labels and the provenance, not the masks (the pipeline's, never edited).
struct ScanContent {
  OccupancyGrid grid;
  std::vector<uint8_t> provenance;
  uint64_t hash() const { return scan_content_hash(grid, provenance); }
  bool operator==(const ScanContent& o) const {
    return grid.labels() == o.grid.labels() && provenance == o.provenance;
  }
};

std::optional<ScanContent> read_content(const Folder& f, uint32_t frame) {
  const fs::path file = edited_path(f.dir, frame);
  if (!fs::exists(file)) return std::nullopt;
  OccupancyIoOptions no_masks;
  no_masks.masks.emplace();
  ScanContent c{read_occupancy(file, f.format, f.spec, Ontology::default_ontology(), no_masks), {}};
  c.provenance = read_provenance(f.dir, frame, c.grid.size());
  return c;
}

std::string utc_now() { return utc_iso8601_now(); }

std::string hex(uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

uint64_t parse_hex(const std::string& text) {
  size_t used = 0;
  const uint64_t v = text.size() == 16 ? std::stoull(text, &used, 16) : 0;
  if (used != 16) throw std::invalid_argument("\"" + text + "\" is not 16 hex digits");
  return v;
}

// base.json's hashes by stem; nullopt without a record.
std::optional<std::map<std::string, uint64_t>> read_base(const fs::path& copy) {
  const fs::path file = checkout_base_path(copy);
  if (!fs::exists(file)) return std::nullopt;
  try {
    const nlohmann::json doc = nlohmann::json::parse(read_file(file));
    if (doc.value("format", "") != kBaseFormat)
      throw DataError(file, std::string("not a ") + kBaseFormat + " file");
    std::map<std::string, uint64_t> scans;
    for (const auto& [stem, h] : doc.at("scans").items()) scans[stem] = parse_hex(h.get<std::string>());
    return scans;
  } catch (const DataError&) {
    throw;
  } catch (const std::exception& e) {
    throw DataError(file, std::string("malformed base record: ") + e.what());
  }
}

bool is_relative_to(const fs::path& inner, const fs::path& outer) {
  const fs::path rel = fs::weakly_canonical(inner).lexically_relative(fs::weakly_canonical(outer));
  return !rel.empty() && *rel.begin() != "..";
}

// Of LABELS's .wildocc only the review progress and the undo history travel: the rest are locks.
bool travels(const fs::path& rel) {
  if (*rel.begin() == ".journal") return false;
  if (*rel.begin() != ".wildocc") return true;
  return rel == fs::path(".wildocc") / "review.json" || rel == fs::path(".wildocc") / "history.bin";
}

void write_base(const fs::path& copy, const fs::path& labels) {
  const Folder folder = open_folder(copy);
  nlohmann::json scans = nlohmann::json::object();
  for (const std::string& stem : labels_folder_stems(copy))
    if (const auto content = read_content(folder, static_cast<uint32_t>(std::stoul(stem))))
      scans[stem] = hex(content->hash());
  const nlohmann::json doc{{"format", kBaseFormat},
                           {"from", fs::absolute(labels).lexically_normal().string()},
                           {"when", utc_now()},
                           {"scans", scans}};
  write_file_atomically(checkout_base_path(copy), doc.dump(1) + "\n");
}
}  // namespace

uint64_t scan_content_hash(const OccupancyGrid& grid, const std::vector<uint8_t>& provenance) {
  return fnv1a(provenance.data(), provenance.size(), grid_hash(grid));
}

fs::path checkout_base_path(const fs::path& copy) {
  return copy / ".wildocc" / "base.json";
}

CheckoutReport checkout_labels(const fs::path& labels, const fs::path& copy) {
  const FolderLock lock = FolderLock::acquire(labels, "wildocc review checkout");
  if (fs::exists(copy) && (!fs::is_directory(copy) || !fs::is_empty(copy)))
    throw DataError(copy, "exists and is not an empty folder (a checkout makes a new copy)");
  if (is_relative_to(copy, labels)) throw DataError(copy, "lies inside " + labels.string());
  fs::create_directories(copy);
  CheckoutReport report;
  for (const auto& entry : fs::recursive_directory_iterator(labels)) {
    if (!entry.is_regular_file()) continue;
    const fs::path rel = entry.path().lexically_relative(labels);
    if (*rel.begin() == ".journal")
      report.left_out.push_back(rel.string() + " (unsaved edits in LABELS: save them there first)");
    if (!travels(rel)) continue;
    fs::create_directories((copy / rel).parent_path());
    write_file_atomically(copy / rel, read_file(entry.path()));
    ++report.files;
  }
  write_base(copy, labels);
  report.scans = labels_folder_stems(copy).size();
  return report;
}

namespace {
struct Copy {
  std::string name;  // as given, for the messages
  Folder folder;
  std::optional<std::map<std::string, uint64_t>> base;
  ReviewProgress progress;
  bool preferred = false;
  std::optional<FolderLock> lock;
  // The recorded hash of a scan, when base.json names it.
  std::optional<uint64_t> base_of(const std::string& stem) const {
    if (!base) return std::nullopt;
    const auto it = base->find(stem);
    return it == base->end() ? std::nullopt : std::optional<uint64_t>(it->second);
  }
};

// The copy's lock keeps a studio from saving into it while it is read. A copy
// on which no lock can be had (read-only, no lock manager) is read as it is.
std::optional<FolderLock> hold_copy(const fs::path& copy) {
  LockHolder holder;
  std::optional<FolderLock> lock;
  try {
    lock = FolderLock::try_acquire(copy, "wildocc review merge", &holder);
  } catch (const DataError&) {
    return std::nullopt;
  }
  if (!lock) throw FolderBusy(copy, holder);
  return lock;
}

std::vector<Copy> open_copies(const fs::path& labels, const std::vector<fs::path>& dirs,
                              const std::optional<fs::path>& prefer) {
  std::vector<Copy> copies;
  bool prefer_found = false;
  for (const fs::path& dir : dirs) {
    if (!fs::is_directory(dir)) throw DataError(dir, "folder does not exist");
    if (fs::equivalent(dir, labels)) throw DataError(dir, "is the folder merged into");
    for (const Copy& c : copies)
      if (fs::equivalent(c.folder.dir, dir)) throw DataError(dir, "given twice");
    check_same_layout(labels, dir);
    Copy c;
    c.name = dir.string();
    c.folder = open_folder(dir);
    c.base = read_base(dir);
    c.progress = read_review_progress(review_progress_path(dir));
    c.preferred = prefer && fs::exists(*prefer) && fs::equivalent(*prefer, dir);
    prefer_found |= c.preferred;
    c.lock = hold_copy(dir);
    copies.push_back(std::move(c));
  }
  if (prefer && !prefer_found)
    throw Error("review merge: --prefer " + prefer->string() + " is none of the copies merged");
  return copies;
}

// Every voxel LABELS's provenance marks holds the same label and provenance in `theirs`.
bool holds_edits_of(const ScanContent& theirs, const ScanContent& ours) {
  for (size_t v = 0; v < ours.provenance.size(); ++v)
    if (ours.provenance[v] != kFromVote &&
        (theirs.grid.labels()[v] != ours.grid.labels()[v] || theirs.provenance[v] != ours.provenance[v]))
      return false;
  return true;
}

// Why LABELS's scan counts as changed since `copy` was taken (the header's
// rule); empty when it provably did not change.
std::string changed_since(const Folder& labels, const Copy& copy, const std::string& stem, uint32_t frame,
                          const std::optional<ScanContent>& ours, const ScanContent& theirs) {
  if (!ours) return "LABELS has no such scan";
  if (const auto base = copy.base_of(stem))
    return ours->hash() == *base ? "" : "LABELS's scan changed since the copy was taken";
  if (!fs::exists(provenance_path(labels.dir, frame))) {
    const fs::path kept = automatic_path(copy.folder.dir, frame);
    if (fs::exists(kept) && read_file(kept) == read_file(edited_path(labels.dir, frame))) return "";
    return "LABELS's grid is not the one the copy started from (regenerated since?)";
  }
  if (holds_edits_of(theirs, *ours))
    return "LABELS holds the scan edited; the copy has all of those edits, but with no base record (copies "
           "made with "
           "`wildocc review checkout` have one) LABELS may have changed since the copy was taken";
  return "LABELS holds the scan edited, and the copy lacks some of those edits: changed since the copy was "
         "taken";
}

struct Candidate {
  const Copy* copy;
  ScanContent content;
  std::string labels_changed;  // changed_since's answer
};

std::vector<std::string> names_of(const std::vector<Candidate>& candidates, bool only_changed_since = false) {
  std::vector<std::string> names;
  for (const Candidate& c : candidates)
    if (!only_changed_since || !c.labels_changed.empty()) names.push_back(c.copy->name);
  return names;
}

std::string joined(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& n : names) text += (text.empty() ? "" : ", ") + n;
  return text;
}

std::optional<MergeConflict> conflict_among(const std::string& stem,
                                            const std::vector<Candidate>& candidates) {
  for (const Candidate& c : candidates)
    if (!(c.content == candidates.front().content)) {
      const auto names = names_of(candidates);
      return MergeConflict{stem, MergeConflictKind::CopiesDisagree, names,
                           "edited differently in " + joined(names)};
    }
  for (const Candidate& c : candidates)
    if (!c.labels_changed.empty())
      return MergeConflict{stem, MergeConflictKind::LabelsChanged, names_of(candidates, true),
                           c.labels_changed + " (" + joined(names_of(candidates, true)) + ")"};
  return std::nullopt;
}

uint64_t changed_voxels(const std::optional<ScanContent>& ours, const ScanContent& theirs) {
  uint64_t n = 0;
  for (size_t v = 0; v < theirs.provenance.size(); ++v)
    n += !ours || ours->grid.labels()[v] != theirs.grid.labels()[v] ||
         ours->provenance[v] != theirs.provenance[v];
  return n;
}

// A scan to write: which copy's version, its hash (checked again when written).
struct ScanPlan {
  uint32_t frame = 0;
  const Copy* from = nullptr;
  uint64_t hash = 0;
  MergedScan merged;
};

// The versions of the scan that copies changed (those holding it edited, their content not LABELS's).
std::vector<Candidate> candidates_for(const Folder& labels, const std::vector<Copy>& copies,
                                      const std::string& stem, uint32_t frame,
                                      const std::optional<ScanContent>& ours, ReviewMergeResult& result) {
  std::vector<Candidate> candidates;
  for (const Copy& copy : copies) {
    if (!fs::exists(provenance_path(copy.folder.dir, frame))) continue;
    std::optional<ScanContent> theirs = read_content(copy.folder, frame);
    if (!theirs) {
      result.notes.push_back(stem + ": " + copy.name + " has its provenance but no grid file: left alone");
      continue;
    }
    if (ours && *theirs == *ours) continue;
    if (const auto base = copy.base_of(stem); base && theirs->hash() == *base)
      continue;  // not changed in the copy
    std::string why = changed_since(labels, copy, stem, frame, ours, *theirs);
    candidates.push_back({&copy, std::move(*theirs), std::move(why)});
  }
  return candidates;
}

std::optional<ScanPlan> plan_scan(const Folder& labels, const std::vector<Copy>& copies,
                                  const std::string& stem, ReviewMergeResult& result) {
  const auto frame = static_cast<uint32_t>(std::stoul(stem));
  const std::optional<ScanContent> ours = read_content(labels, frame);
  const std::vector<Candidate> candidates = candidates_for(labels, copies, stem, frame, ours, result);
  if (candidates.empty()) return std::nullopt;
  const std::optional<MergeConflict> conflict = conflict_among(stem, candidates);
  const auto chosen = conflict ? std::find_if(candidates.begin(), candidates.end(),
                                              [](const Candidate& c) { return c.copy->preferred; })
                               : candidates.begin();
  if (chosen == candidates.end()) {
    result.conflicts.push_back(*conflict);
    return std::nullopt;
  }
  // A save would drop a crashed studio's unsaved edits of the scan (save_edited_scan removes the journal).
  if (fs::exists(journal_path(labels.dir, frame))) {
    result.conflicts.push_back(
        {stem, MergeConflictKind::UnsavedInLabels, names_of(candidates),
         "LABELS has unsaved edits of the scan (.journal): open LABELS in the studio, save or "
         "discard them, and merge again"});
    return std::nullopt;
  }
  return ScanPlan{frame,
                  chosen->copy,
                  chosen->content.hash(),
                  {stem, chosen->copy->name, changed_voxels(ours, chosen->content), conflict}};
}

// The stems some copy holds edited, in order.
std::vector<std::string> edited_stems(const std::vector<Copy>& copies) {
  std::vector<std::string> stems;
  for (const Copy& copy : copies)
    for (const std::string& stem : labels_folder_stems(copy.folder.dir))
      if (fs::exists(provenance_path(copy.folder.dir, static_cast<uint32_t>(std::stoul(stem)))))
        stems.push_back(stem);
  std::sort(stems.begin(), stems.end());
  stems.erase(std::unique(stems.begin(), stems.end()), stems.end());
  return stems;
}

// Review status of the copies merged into `progress`: LABELS's as it will be
// once the planned scans are written (`after`: a scan's content hash then).
class ReviewMerger {
 public:
  ReviewMerger(const Folder& labels, const std::vector<ScanPlan>& plans, ReviewProgress& progress,
               ReviewMergeResult& result)
      : labels_(labels), progress_(progress), result_(result) {
    for (const ScanPlan& p : plans) after_[p.frame] = p.hash;
  }

  void merge(const Copy& copy) {
    for (const auto& [frame, seconds] : copy.progress.times())
      if (const double more = seconds - progress_.seconds(frame); more > 0) {
        progress_.add_seconds(frame, more);
        result_.seconds += more;
      }
    std::vector<uint32_t> frames;
    for (const auto& [frame, verdict] : copy.progress.verdicts()) frames.push_back(frame);
    for (const auto& [frame, marks] : copy.progress.scans()) frames.push_back(frame);
    std::sort(frames.begin(), frames.end());
    frames.erase(std::unique(frames.begin(), frames.end()), frames.end());
    for (uint32_t frame : frames) merge_scan(copy, frame);
  }

 private:
  void merge_scan(const Copy& copy, uint32_t frame) {
    const ScanVerdict theirs = copy.progress.verdict(frame), ours = progress_.verdict(frame);
    const bool verdict = theirs.status != ScanStatus::Unreviewed && theirs != ours &&
                         (ours.status == ScanStatus::Unreviewed || theirs.when > ours.when);
    size_t marks = 0;
    for (const auto& [voxel, mark] : copy.progress.of_scan(frame))
      marks += progress_.mark_of(frame, voxel) != mark;
    if (!verdict && marks == 0) return;
    if (!holds_version_of(copy, frame)) {
      result_.notes.push_back(layout::frame_name(frame) + ": " + copy.name +
                              "'s review of the scan (verdict, queue marks) "
                              "left out: LABELS does not hold the copy's version of it");
      return;
    }
    if (verdict) progress_.set_verdict(frame, theirs);
    for (const auto& [voxel, mark] : copy.progress.of_scan(frame)) progress_.mark(frame, voxel, mark);
    result_.verdicts += verdict;
    result_.marks += marks;
  }

  bool holds_version_of(const Copy& copy, uint32_t frame) {
    if (!after_.count(frame)) {
      const auto ours = read_content(labels_, frame);
      after_[frame] = ours ? std::optional<uint64_t>(ours->hash()) : std::nullopt;
    }
    const auto theirs = read_content(copy.folder, frame);
    return theirs && after_[frame] && *after_[frame] == theirs->hash();
  }

  const Folder& labels_;
  ReviewProgress& progress_;
  ReviewMergeResult& result_;
  std::map<uint32_t, std::optional<uint64_t>> after_;
};

void write_planned(const Folder& labels, const ScanPlan& plan) {
  const std::optional<ScanContent> content = read_content(plan.from->folder, plan.frame);
  if (!content || content->hash() != plan.hash)
    throw DataError(edited_path(plan.from->folder.dir, plan.frame),
                    "changed while the merge ran: merge again");
  save_edited_scan(labels.dir, plan.frame, labels.spec, content->grid, content->provenance, labels.format);
}
}  // namespace

ReviewMergeResult merge_review_copies(const fs::path& labels_dir, const std::vector<fs::path>& copy_dirs,
                                      const std::optional<fs::path>& prefer) {
  const FolderLock lock = FolderLock::acquire(labels_dir, "wildocc review merge");
  const Folder labels = open_folder(labels_dir);
  const std::vector<Copy> copies = open_copies(labels_dir, copy_dirs, prefer);
  const ReviewProgress before = read_review_progress(review_progress_path(labels_dir));
  ReviewMergeResult result;
  for (const Copy& copy : copies)
    for (uint32_t frame : journaled_frames(copy.folder.dir))
      result.notes.push_back(layout::frame_name(frame) + ": " + copy.name +
                             " has unsaved edits of the scan (.journal): only "
                             "what was saved there is merged");
  std::vector<ScanPlan> plans;
  for (const std::string& stem : edited_stems(copies))
    if (auto plan = plan_scan(labels, copies, stem, result)) plans.push_back(std::move(*plan));
  ReviewProgress progress = before;
  ReviewMerger review(labels, plans, progress, result);
  for (const Copy& copy : copies) review.merge(copy);
  // Decided whole; now written: the scans, then the review status that may judge them.
  for (const ScanPlan& plan : plans) {
    write_planned(labels, plan);
    result.merged.push_back(plan.merged);
  }
  if (!(progress == before)) write_review_progress(review_progress_path(labels_dir), progress);
  return result;
}

}  // namespace wildocc
