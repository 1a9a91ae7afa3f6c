#pragma once
// A review campaign over a labels folder (docs/label-editing.md, "A review
// campaign"): reproducible spot-check samples of its scans, and the report of
// where the campaign stands, one row per scan, from the folder's files alone
// (.wildocc/review.json, the provenance side files, eval --per-scan's CSV).
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/editing/review_progress.h"

namespace wildocc {

// The stems of the folder's scans (its NNNNNN grid files; side files and the
// pipeline's NNNNNN.auto.npy left out), in order. Throws DataError for a
// folder that does not exist.
std::vector<std::string> labels_folder_stems(const std::filesystem::path& labels);

// A spot-check sample: ceil(n · percent / 100) of the stems (at least one),
// one from each of as many runs of consecutive scans of equal length (so the
// sample spreads over the sequence), drawn by a Mersenne twister seeded with
// `seed`: the same stems, seed and percent give the same sample anywhere.
// Throws Error for a percent outside (0, 100].
std::vector<std::string> review_sample(const std::vector<std::string>& stems, double percent, uint64_t seed);

struct ReviewRow {
  std::string stem;
  ScanVerdict verdict;
  uint64_t hand_voxels = 0, prediction_voxels = 0;  // from NNNNNN_provenance.npz
  size_t queue_done = 0, queue_skipped = 0;          // the vote review queue's marks
  double seconds = 0;                                // active review time (the studio's)
  std::optional<double> miou, rayiou;                // from eval --per-scan's CSV in the folder
};
std::vector<ReviewRow> review_rows(const std::filesystem::path& labels);
// stem,status,reviewer,when,comment,seconds,hand_voxels,prediction_voxels,queue_done,queue_skipped,miou,rayiou
std::string review_report_csv(const std::vector<ReviewRow>& rows);
// "80 scans: 12 reviewed (15.0 %), 10 accepted, 2 rejected, 68 unreviewed; 3412 voxels changed by hand, ...;
// 0.4 h spent, 2.1 h projected for the rest (the reviewed scans' mean time each)"
std::string review_summary(const std::vector<ReviewRow>& rows);

}  // namespace wildocc
