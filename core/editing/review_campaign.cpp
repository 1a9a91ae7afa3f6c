#include "core/editing/review_campaign.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

#include "core/common/error.h"
#include "core/formats/npz.h"
#include "core/metrics/per_scan_scores.h"

namespace wildocc {
namespace fs = std::filesystem;

namespace {
bool is_frame_stem(const std::string& stem) {
  return !stem.empty() && stem.size() <= 9 && stem.find_first_not_of("0123456789") == std::string::npos;
}

// The hand-edited and accepted-prediction voxels a provenance side file lists.
std::pair<uint64_t, uint64_t> provenance_counts(const fs::path& file) {
  if (!fs::exists(file)) return {0, 0};
  const auto arrays = read_npz(file, [](const std::string& name) { return name == "provenance"; });
  const auto it = arrays.find("provenance");
  if (it == arrays.end()) throw DataError(file, "no 'provenance' array");
  uint64_t hand = 0, prediction = 0;
  const uint8_t* p = it->second.as<uint8_t>();
  for (size_t n = 0; n < it->second.element_count(); ++n) hand += p[n] == 1, prediction += p[n] == 2;
  return {hand, prediction};
}

std::string csv_cell(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

std::string fixed(double v, int digits) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}
}  // namespace

std::vector<std::string> labels_folder_stems(const fs::path& labels) {
  if (!fs::is_directory(labels)) throw DataError(labels, "folder does not exist");
  std::vector<std::string> stems;
  for (const auto& entry : fs::directory_iterator(labels)) {
    const fs::path& p = entry.path();
    if (!entry.is_regular_file() || (p.extension() != ".npy" && p.extension() != ".npz")) continue;
    if (is_frame_stem(p.stem().string())) stems.push_back(p.stem().string());
  }
  std::sort(stems.begin(), stems.end());
  stems.erase(std::unique(stems.begin(), stems.end()), stems.end());
  return stems;
}

std::vector<std::string> review_sample(const std::vector<std::string>& stems, double percent, uint64_t seed) {
  if (!(percent > 0 && percent <= 100)) throw Error("review sample: the percent must be in (0, 100]");
  if (stems.empty()) return {};
  const size_t n = stems.size();
  const size_t k = std::clamp<size_t>(static_cast<size_t>(std::ceil(static_cast<double>(n) * percent / 100 - 1e-9)), 1, n);
  std::mt19937_64 rng(seed);
  std::vector<std::string> sample;
  for (size_t s = 0; s < k; ++s) {
    // Run s: scans [s·n/k, (s+1)·n/k); one drawn from it (modulo: the same on every platform).
    const size_t first = s * n / k, last = (s + 1) * n / k;
    sample.push_back(stems[first + static_cast<size_t>(rng() % (last - first))]);
  }
  return sample;
}

std::vector<ReviewRow> review_rows(const fs::path& labels) {
  const std::vector<std::string> stems = labels_folder_stems(labels);
  const ReviewProgress progress = read_review_progress(review_progress_path(labels));
  std::optional<PerScanScores> scores;
  if (const auto csv = find_per_scan_csv(labels)) scores = read_per_scan_csv(*csv);
  std::string miou_column;
  if (scores)
    for (const std::string& c : scores->columns)
      if (c == "miou" || c.ends_with("_miou")) {
        miou_column = c;
        break;
      }
  std::vector<ReviewRow> rows;
  for (const std::string& stem : stems) {
    ReviewRow row;
    row.stem = stem;
    const auto frame = static_cast<uint32_t>(std::stoul(stem));
    row.verdict = progress.verdict(frame);
    std::tie(row.hand_voxels, row.prediction_voxels) = provenance_counts(labels / (stem + "_provenance.npz"));
    row.queue_done = progress.count(frame, ReviewMark::Done);
    row.queue_skipped = progress.count(frame, ReviewMark::Skipped);
    row.seconds = progress.seconds(frame);
    if (scores) {
      row.miou = scores->value("", stem, miou_column);
      row.rayiou = scores->value("", stem, "rayiou");
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

std::string review_report_csv(const std::vector<ReviewRow>& rows) {
  std::ostringstream out;
  out << "stem,status,reviewer,when,comment,seconds,hand_voxels,prediction_voxels,queue_done,queue_skipped,miou,rayiou\n";
  for (const ReviewRow& r : rows)
    out << r.stem << ',' << scan_status_name(r.verdict.status) << ',' << csv_cell(r.verdict.user) << ',' << r.verdict.when << ','
        << csv_cell(r.verdict.comment) << ',' << fixed(r.seconds, 1) << ',' << r.hand_voxels << ',' << r.prediction_voxels << ',' << r.queue_done << ','
        << r.queue_skipped << ',' << (r.miou ? fixed(*r.miou, 6) : "") << ',' << (r.rayiou ? fixed(*r.rayiou, 6) : "") << '\n';
  return out.str();
}

std::string review_summary(const std::vector<ReviewRow>& rows) {
  size_t accepted = 0, rejected = 0;
  uint64_t hand = 0, prediction = 0;
  double spent = 0, spent_on_reviewed = 0;
  for (const ReviewRow& r : rows) {
    spent += r.seconds;
    if (r.verdict.status != ScanStatus::Unreviewed) spent_on_reviewed += r.seconds;
    accepted += r.verdict.status == ScanStatus::Accepted;
    rejected += r.verdict.status == ScanStatus::Rejected;
    hand += r.hand_voxels;
    prediction += r.prediction_voxels;
  }
  const size_t reviewed = accepted + rejected;
  const double share = rows.empty() ? 0 : 100.0 * static_cast<double>(reviewed) / static_cast<double>(rows.size());
  return std::to_string(rows.size()) + " scans: " + std::to_string(reviewed) + " reviewed (" + fixed(share, 1) + " %), " +
         std::to_string(accepted) + " accepted, " + std::to_string(rejected) + " rejected, " +
         std::to_string(rows.size() - reviewed) + " unreviewed; " + std::to_string(hand) + " voxels changed by hand, " +
         std::to_string(prediction) + " from accepted predictions; " + fixed(spent / 3600, 1) + " h spent, " +
         (reviewed ? fixed(spent_on_reviewed / static_cast<double>(reviewed) * static_cast<double>(rows.size() - reviewed) / 3600, 1) + " h projected for the rest"
                   : std::string("no reviewed scan to project from")) +
         "\n";
}

}  // namespace wildocc
