#include "core/editing/review_progress.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <stdexcept>

#include "core/common/atomic_file.h"
#include "core/common/error.h"
#include "core/rellis/layout.h"

namespace wildocc {
namespace fs = std::filesystem;

namespace {
constexpr const char* kFormat = "wildocc-review-1";

// A voxel index as the file stores it: a whole number 0 to 2^32 - 1. (A
// float or a larger number converted as it is would be undefined behaviour:
// tests/fuzz/corpus/fuzz_review_progress/regression-float-index-ed9d59ec.)
uint32_t voxel_index(const nlohmann::json& value) {
  if (!value.is_number_unsigned() || value.get<uint64_t>() > UINT32_MAX)
    throw std::invalid_argument("voxel index " + value.dump() + " is not a whole number from 0 to 4294967295");
  return static_cast<uint32_t>(value.get<uint64_t>());
}

// A scan's key: its frame number in digits (layout::frame_name), nothing else.
uint32_t frame_of(const std::string& name) {
  if (name.empty() || name.size() > 9 || name.find_first_not_of("0123456789") != std::string::npos)
    throw std::invalid_argument("scan key \"" + name + "\" is not a frame number");
  return static_cast<uint32_t>(std::stoul(name));
}
const std::map<uint32_t, ReviewMark> kNoMarks;
}  // namespace

void ReviewProgress::mark(uint32_t frame, uint32_t voxel, ReviewMark mark) {
  if (mark == ReviewMark::None) {
    auto it = marks_.find(frame);
    if (it == marks_.end()) return;
    it->second.erase(voxel);
    if (it->second.empty()) marks_.erase(it);
    return;
  }
  marks_[frame][voxel] = mark;
}

ReviewMark ReviewProgress::mark_of(uint32_t frame, uint32_t voxel) const {
  const auto& scan = of_scan(frame);
  const auto it = scan.find(voxel);
  return it == scan.end() ? ReviewMark::None : it->second;
}

const std::map<uint32_t, ReviewMark>& ReviewProgress::of_scan(uint32_t frame) const {
  const auto it = marks_.find(frame);
  return it == marks_.end() ? kNoMarks : it->second;
}

size_t ReviewProgress::count(uint32_t frame, ReviewMark mark) const {
  size_t n = 0;
  for (const auto& [voxel, m] : of_scan(frame)) n += m == mark;
  return n;
}

fs::path review_progress_path(const fs::path& labels_dir) {
  return labels_dir / ".wildocc" / "review.json";
}

void write_review_progress(const fs::path& file, const ReviewProgress& progress) {
  fs::create_directories(file.parent_path());
  nlohmann::json doc{{"format", kFormat}, {"scans", nlohmann::json::object()}};
  for (const auto& [frame, marks] : progress.scans()) {
    nlohmann::json done = nlohmann::json::array(), skipped = nlohmann::json::array();
    for (const auto& [voxel, m] : marks) (m == ReviewMark::Done ? done : skipped).push_back(voxel);
    doc["scans"][layout::frame_name(frame)] = {{"done", done}, {"skipped", skipped}};
  }
  write_file_atomically(file, doc.dump(1) + "\n");
}

ReviewProgress read_review_progress(const fs::path& file) {
  ReviewProgress progress;
  if (!fs::exists(file)) return progress;
  try {
    const nlohmann::json doc = nlohmann::json::parse(read_file(file));
    if (doc.value("format", "") != kFormat) throw DataError(file, std::string("not a ") + kFormat + " file");
    for (const auto& [name, scan] : doc.at("scans").items()) {
      const uint32_t frame = frame_of(name);
      for (const auto& voxel : scan.at("done")) progress.mark(frame, voxel_index(voxel), ReviewMark::Done);
      for (const auto& voxel : scan.at("skipped")) progress.mark(frame, voxel_index(voxel), ReviewMark::Skipped);
    }
  } catch (const DataError&) {
    throw;
  } catch (const std::exception& e) {
    throw DataError(file, std::string("malformed review progress: ") + e.what());
  }
  return progress;
}

}  // namespace wildocc
