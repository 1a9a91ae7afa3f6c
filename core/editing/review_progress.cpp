#include "core/editing/review_progress.h"

#include "core/common/system_names.h"
#include "core/editing/scan_locks.h"

#include <nlohmann/json.hpp>

#include <pwd.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <ctime>
#include <stdexcept>

#include "core/common/atomic_file.h"
#include "core/common/error.h"
#include "core/rellis/layout.h"

namespace wildocc {
namespace fs = std::filesystem;

namespace {
// -2 added the scans' verdicts; -1 files (voxel marks only) are still read.
constexpr const char* kFormat = "wildocc-review-2";
constexpr const char* kFormatBefore = "wildocc-review-1";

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

const char* scan_status_name(ScanStatus status) {
  switch (status) {
    case ScanStatus::Accepted: return "accepted";
    case ScanStatus::Rejected: return "rejected";
    case ScanStatus::Unreviewed: break;
  }
  return "unreviewed";
}

ScanVerdict verdict_now(ScanStatus status, std::string user, std::string comment) {
  return {status, std::move(user), utc_iso8601_now(), std::move(comment)};
}

std::string review_user() {
  if (const char* name = std::getenv("WILDOCC_USER"); name && *name) return name;
  if (const passwd* pw = getpwuid(getuid()); pw && pw->pw_name && *pw->pw_name) return pw->pw_name;
  if (const char* name = std::getenv("USER"); name && *name) return name;
  return "unknown";
}

void ReviewProgress::set_verdict(uint32_t frame, ScanVerdict verdict) {
  if (verdict.status == ScanStatus::Unreviewed) verdicts_.erase(frame);
  else verdicts_[frame] = std::move(verdict);
}

ScanVerdict ReviewProgress::verdict(uint32_t frame) const {
  const auto it = verdicts_.find(frame);
  return it == verdicts_.end() ? ScanVerdict{} : it->second;
}

void ReviewProgress::add_seconds(uint32_t frame, double seconds) {
  if (seconds > 0 && std::isfinite(seconds)) seconds_[frame] += seconds;
}

double ReviewProgress::seconds(uint32_t frame) const {
  const auto it = seconds_.find(frame);
  return it == seconds_.end() ? 0.0 : it->second;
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
  nlohmann::json verdicts = nlohmann::json::object();
  for (const auto& [frame, v] : progress.verdicts())
    verdicts[layout::frame_name(frame)] = {{"status", scan_status_name(v.status)}, {"user", v.user}, {"when", v.when}, {"comment", v.comment}};
  doc["verdicts"] = verdicts;
  nlohmann::json times = nlohmann::json::object();
  for (const auto& [frame, seconds] : progress.times()) times[layout::frame_name(frame)] = seconds;
  doc["seconds"] = times;
  write_file_atomically(file, doc.dump(1) + "\n");
}

ReviewProgress read_review_progress(const fs::path& file) {
  ReviewProgress progress;
  if (!fs::exists(file)) return progress;
  try {
    const nlohmann::json doc = nlohmann::json::parse(read_file(file));
    const std::string format = doc.value("format", "");
    if (format != kFormat && format != kFormatBefore) throw DataError(file, std::string("not a ") + kFormat + " file");
    for (const auto& [name, scan] : doc.at("scans").items()) {
      const uint32_t frame = frame_of(name);
      for (const auto& voxel : scan.at("done")) progress.mark(frame, voxel_index(voxel), ReviewMark::Done);
      for (const auto& voxel : scan.at("skipped")) progress.mark(frame, voxel_index(voxel), ReviewMark::Skipped);
    }
    if (doc.contains("verdicts"))
      for (const auto& [name, v] : doc.at("verdicts").items()) {
        const std::string status = v.at("status").get<std::string>();
        ScanVerdict verdict;
        if (status == "accepted") verdict.status = ScanStatus::Accepted;
        else if (status == "rejected") verdict.status = ScanStatus::Rejected;
        else throw std::invalid_argument("scan " + name + ": status \"" + status + "\" is neither accepted nor rejected");
        verdict.user = v.at("user").get<std::string>();
        verdict.when = v.at("when").get<std::string>();
        verdict.comment = v.at("comment").get<std::string>();
        progress.set_verdict(frame_of(name), std::move(verdict));
      }
    if (doc.contains("seconds"))
      for (const auto& [name, seconds] : doc.at("seconds").items()) {
        if (!seconds.is_number() || !(seconds.get<double>() >= 0)) throw std::invalid_argument("scan " + name + ": seconds " + seconds.dump());
        progress.add_seconds(frame_of(name), seconds.get<double>());
      }
  } catch (const DataError&) {
    throw;
  } catch (const std::exception& e) {
    throw DataError(file, std::string("malformed review progress: ") + e.what());
  }
  return progress;
}

}  // namespace wildocc

namespace wildocc {

namespace {
template <class Map>
void take_entry(Map& into, const Map& from, uint32_t frame) {
  if (const auto found = from.find(frame); found != from.end()) into[frame] = found->second;
  else into.erase(frame);
}
}  // namespace

ReviewProgress ReviewProgress::with_scans_of(const ReviewProgress& ours, const std::set<uint32_t>& frames) const {
  ReviewProgress merged = *this;
  for (uint32_t frame : frames) {
    take_entry(merged.marks_, ours.marks_, frame);
    take_entry(merged.verdicts_, ours.verdicts_, frame);
    take_entry(merged.seconds_, ours.seconds_, frame);
  }
  return merged;
}

ReviewProgress merge_review_progress(const std::filesystem::path& labels_dir, const ReviewProgress& ours,
                                     const std::set<uint32_t>& frames) {
  ReviewProgress merged;
  with_folder_guard(labels_dir, [&] {
    const std::filesystem::path file = review_progress_path(labels_dir);
    merged = read_review_progress(file).with_scans_of(ours, frames);
    write_review_progress(file, merged);
  });
  return merged;
}

}  // namespace wildocc
