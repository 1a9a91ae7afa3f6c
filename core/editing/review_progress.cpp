#include "core/editing/review_progress.h"

#include <nlohmann/json.hpp>

#include "core/common/atomic_file.h"
#include "core/common/error.h"
#include "core/rellis/layout.h"

namespace wildocc {
namespace fs = std::filesystem;

namespace {
constexpr const char* kFormat = "wildocc-review-1";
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
      const uint32_t frame = static_cast<uint32_t>(std::stoul(name));
      for (uint32_t voxel : scan.at("done").get<std::vector<uint32_t>>())
        progress.mark(frame, voxel, ReviewMark::Done);
      for (uint32_t voxel : scan.at("skipped").get<std::vector<uint32_t>>())
        progress.mark(frame, voxel, ReviewMark::Skipped);
    }
  } catch (const DataError&) {
    throw;
  } catch (const std::exception& e) {
    throw DataError(file, std::string("malformed review progress: ") + e.what());
  }
  return progress;
}

}  // namespace wildocc
