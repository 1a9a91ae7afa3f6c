#pragma once
// How far a person got through the review queue of a labels folder, per scan
// and voxel: done (looked at and settled) or skipped (passed over, to come
// back to). Kept in DIR/.wildocc/review.json so that it survives a restart and
// a change of folder; written atomically after every mark.
#include <cstdint>
#include <filesystem>
#include <map>

namespace wildocc {

enum class ReviewMark : uint8_t { None = 0, Done = 1, Skipped = 2 };

class ReviewProgress {
 public:
  void mark(uint32_t frame, uint32_t voxel, ReviewMark mark);
  ReviewMark mark_of(uint32_t frame, uint32_t voxel) const;
  // Marks of one scan, by linear voxel index.
  const std::map<uint32_t, ReviewMark>& of_scan(uint32_t frame) const;
  size_t count(uint32_t frame, ReviewMark mark) const;
  bool empty() const { return marks_.empty(); }
  const std::map<uint32_t, std::map<uint32_t, ReviewMark>>& scans() const { return marks_; }
  bool operator==(const ReviewProgress&) const = default;

 private:
  std::map<uint32_t, std::map<uint32_t, ReviewMark>> marks_;
};

std::filesystem::path review_progress_path(const std::filesystem::path& labels_dir);
// Atomic; creates DIR/.wildocc.
void write_review_progress(const std::filesystem::path& file, const ReviewProgress& progress);
// Empty progress when the file does not exist; DataError naming the file when it is not ours or is malformed.
ReviewProgress read_review_progress(const std::filesystem::path& file);

}  // namespace wildocc
