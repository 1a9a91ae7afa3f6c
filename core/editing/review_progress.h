#pragma once
// How far a person got through the review queue of a labels folder, per scan
// and voxel: done (looked at and settled) or skipped (passed over, to come
// back to); and each scan's verdict in a review campaign: accepted or
// rejected, by whom, when, why (docs/label-editing.md, "A review campaign").
// Kept in DIR/.wildocc/review.json so that it survives a restart and a change
// of folder; written atomically after every mark.
#include <cstdint>
#include <filesystem>
#include <map>
#include <set>
#include <string>

namespace wildocc {

enum class ReviewMark : uint8_t { None = 0, Done = 1, Skipped = 2 };

enum class ScanStatus : uint8_t { Unreviewed = 0, Accepted = 1, Rejected = 2 };
const char* scan_status_name(ScanStatus status);  // unreviewed, accepted, rejected

struct ScanVerdict {
  ScanStatus status = ScanStatus::Unreviewed;
  std::string user;     // who gave it (review_user())
  std::string when;     // UTC, ISO 8601 (2026-12-24T09:40:00Z)
  std::string comment;  // why it was rejected (may be empty when accepted)
  bool operator==(const ScanVerdict&) const = default;
};
// A verdict given now by `user`.
ScanVerdict verdict_now(ScanStatus status, std::string user, std::string comment = {});
// The reviewer's name: WILDOCC_USER, else the OS user, else "unknown".
std::string review_user();

class ReviewProgress {
 public:
  void mark(uint32_t frame, uint32_t voxel, ReviewMark mark);
  ReviewMark mark_of(uint32_t frame, uint32_t voxel) const;
  // Marks of one scan, by linear voxel index.
  const std::map<uint32_t, ReviewMark>& of_scan(uint32_t frame) const;
  size_t count(uint32_t frame, ReviewMark mark) const;
  bool empty() const { return marks_.empty(); }
  const std::map<uint32_t, std::map<uint32_t, ReviewMark>>& scans() const { return marks_; }
  // A scan's verdict; Unreviewed takes it back.
  void set_verdict(uint32_t frame, ScanVerdict verdict);
  ScanVerdict verdict(uint32_t frame) const;
  const std::map<uint32_t, ScanVerdict>& verdicts() const { return verdicts_; }
  // Active review time spent on a scan, in seconds (the studio adds to it).
  void add_seconds(uint32_t frame, double seconds);
  double seconds(uint32_t frame) const;
  const std::map<uint32_t, double>& times() const { return seconds_; }
  bool operator==(const ReviewProgress&) const = default;
  // This progress with `frames` taken from `ours` (marks, verdict, time; an
  // absent entry there removes this one's): how a labeller's changes go into
  // the review file that other labellers of the folder write too.
  ReviewProgress with_scans_of(const ReviewProgress& ours, const std::set<uint32_t>& frames) const;

 private:
  std::map<uint32_t, std::map<uint32_t, ReviewMark>> marks_;
  std::map<uint32_t, ScanVerdict> verdicts_;
  std::map<uint32_t, double> seconds_;
};

std::filesystem::path review_progress_path(const std::filesystem::path& labels_dir);
// Atomic; creates DIR/.wildocc.
void write_review_progress(const std::filesystem::path& file, const ReviewProgress& progress);
// Empty progress when the file does not exist; DataError naming the file when it is not ours or is malformed.
ReviewProgress read_review_progress(const std::filesystem::path& file);
// Several labellers on one folder: under the folder's guard lock
// (core/editing/scan_locks.h), reads the file, puts `ours`'s `frames` into it,
// writes it atomically and returns what it now holds (everyone's).
ReviewProgress merge_review_progress(const std::filesystem::path& labels_dir, const ReviewProgress& ours,
                                     const std::set<uint32_t>& frames);

}  // namespace wildocc
