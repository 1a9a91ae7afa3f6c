#pragma once
// Offline copies of a labels folder brought back into it (`wildocc review
// checkout` / `review merge`; docs/label-editing.md, "A review campaign").
// A copy is the folder copied whole (`cp -r`, or `review checkout`, which
// also records what each scan held then); reviewers edit and judge scans in
// their copies, and the merge brings each copy's hand-edited scans (those
// with NNNNNN_provenance.npz in the copy) and their review status back.
//
// Nothing is overwritten silently. A scan's content is its labels and its
// provenance (one byte a voxel). For each scan a copy holds edited:
//   - the copy's scan equals LABELS's: nothing to do;
//   - with a base record (COPY/.wildocc/base.json, written by checkout) that
//     names the scan: the copy changed it iff its content's hash differs from
//     the recorded one, and LABELS changed it since iff LABELS's does;
//   - without one (a plain `cp -r`, or a scan the record lacks), the copy
//     counts as having changed it, and LABELS as unchanged since only when
//     LABELS's scan was never saved edited (no NNNNNN_provenance.npz: a
//     save always writes one, and `generate` never replaces a scan that has
//     one) and its grid file is byte for byte the copy's NNNNNN.auto.npy (the
//     grid the copy's first save kept). A scan LABELS holds edited counts as
//     changed since: an edit made there after the copy cannot be told from
//     one made before it (an undone edit leaves no trace), so it is a
//     conflict even when the copy holds all of LABELS's edits (the conflict
//     then says so). A scan LABELS lacks counts as changed since, either way.
// A scan changed by one or more copies, all to the same content, is written
// into LABELS unless LABELS changed it since one of them. Conflicts — copies
// that changed a scan to different contents, or LABELS changed since — are
// listed and not written, unless `prefer` names one of the copies that
// changed the scan: its version is written. A scan with unsaved edits in
// LABELS (a journal in LABELS/.journal) is never written, preferred or not.
//
// Review status (.wildocc/review.json) of each copy, in the order given:
//   - a verdict, and the scan's review queue marks (the copy's win voxel by
//     voxel), come in only where LABELS holds the copy's version of the scan
//     after the merge (merged, or the same all along): a verdict judges a
//     content. The copy's verdict replaces LABELS's when LABELS's scan is
//     unreviewed or the copy's is newer (`when`, ISO 8601, compared as text);
//   - seconds: the larger of LABELS's and the copy's, for every scan. A copy
//     starts with LABELS's seconds, so a sum would count them twice; the
//     maximum never counts time twice and a merge run again changes nothing
//     (it misses time spent on one scan on both sides after the copy).
// A merge run again after a partial one (conflicts left) brings in nothing
// twice.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/grid/occupancy_grid.h"

namespace wildocc {

// What a merge compares a scan by: FNV-1a over its labels, then on over its provenance bytes.
uint64_t scan_content_hash(const OccupancyGrid& grid, const std::vector<uint8_t>& provenance);

// COPY/.wildocc/base.json: {"format": "wildocc-base-1", "from": LABELS, "when": ISO 8601,
// "scans": {"000123": "<16 hex digits: scan_content_hash>"}}.
std::filesystem::path checkout_base_path(const std::filesystem::path& copy);

struct CheckoutReport {
  size_t scans = 0, files = 0;
  std::vector<std::string> left_out;  // files not copied, and why (unsaved edits in .journal)
};

// Copies LABELS into COPY (absent or empty), every file written atomically:
// the scans and side files, and of .wildocc the review progress and the undo
// history (not the locks); LABELS's journals of unsaved edits are left out
// and listed. Then base.json, last: a copy without it is treated as a plain
// `cp -r`. Holds LABELS's lock meanwhile (a studio editing it keeps it out).
// Throws DataError for a COPY that holds files, or files that fail.
CheckoutReport checkout_labels(const std::filesystem::path& labels, const std::filesystem::path& copy);

enum class MergeConflictKind {
  CopiesDisagree,   // copies changed the scan to different contents
  LabelsChanged,    // LABELS's scan changed since the copy was taken (or cannot be known not to have)
  UnsavedInLabels,  // LABELS has unsaved edits of the scan (.journal): never written
};

struct MergeConflict {
  std::string stem;
  MergeConflictKind kind;
  std::vector<std::string> copies;  // the copies concerned, as given
  std::string why;                  // one line for the user
};

struct MergedScan {
  std::string stem, copy;                // the copy whose version was written
  uint64_t voxels = 0;                   // voxels whose label or provenance changed in LABELS
  std::optional<MergeConflict> settled;  // the conflict `prefer` settled, if any
};

struct ReviewMergeResult {
  std::vector<MergedScan> merged;
  std::vector<MergeConflict> conflicts;  // not written
  size_t verdicts = 0, marks = 0;        // verdicts and queue marks brought in
  double seconds = 0;                    // review time added to LABELS's (the larger-of rule)
  std::vector<std::string> notes;        // what was left alone besides conflicts, and why
  bool ok() const { return conflicts.empty(); }
};

// Merges COPIES into LABELS by the rules above, holding LABELS's lock
// exclusively (and each copy's where it can be had: a read-only copy is read
// without; FolderBusy when a studio holds one). Everything is read and
// decided before anything is written. Throws DataError for an unreadable
// folder or file, a copy on another grid or format, a copy that is LABELS or
// is given twice; Error for `prefer` naming none of the copies.
ReviewMergeResult merge_review_copies(const std::filesystem::path& labels,
                                      const std::vector<std::filesystem::path>& copies,
                                      const std::optional<std::filesystem::path>& prefer = std::nullopt);

}  // namespace wildocc
