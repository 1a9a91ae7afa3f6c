#include "core/metrics/per_scan_scores.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "core/common/error.h"

namespace wildocc {
namespace fs = std::filesystem;

namespace {
constexpr const char* kHeaderStart = "sequence,stem,";

std::vector<std::string> split_commas(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

bool is_per_scan_csv(const fs::path& file) {
  std::ifstream in(file);
  std::string header;
  return in && std::getline(in, header) && header.rfind(kHeaderStart, 0) == 0;
}

std::string percent(double v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%.1f", 100 * v);
  return buf;
}
}  // namespace

std::optional<double> PerScanScores::value(const std::string& sequence, const std::string& stem, const std::string& column) const {
  size_t c = 0;
  while (c < columns.size() && columns[c] != column) ++c;
  if (c == columns.size()) return std::nullopt;
  auto it = rows.find({sequence, stem});
  if (it == rows.end()) it = rows.find({"", stem});
  if (it == rows.end() || std::isnan(it->second[c])) return std::nullopt;
  return it->second[c];
}

std::string PerScanScores::summary(const std::string& sequence, const std::string& stem) const {
  std::string miou_column;
  for (const std::string& c : columns)
    if (c == "miou" || c.ends_with("_miou")) {
      miou_column = c;
      break;
    }
  std::string text;
  if (const auto miou = value(sequence, stem, miou_column)) text = "mIoU " + percent(*miou);
  if (const auto ray = value(sequence, stem, "rayiou")) text += (text.empty() ? "" : " · ") + std::string("RayIoU ") + percent(*ray);
  return text;
}

std::optional<fs::path> find_per_scan_csv(const fs::path& folder) {
  if (fs::exists(folder / "per_scan.csv") && is_per_scan_csv(folder / "per_scan.csv")) return folder / "per_scan.csv";
  std::error_code ec;
  std::optional<fs::path> first;
  for (const auto& entry : fs::directory_iterator(folder, ec))
    if (entry.path().extension() == ".csv" && (!first || entry.path() < *first) && is_per_scan_csv(entry.path())) first = entry.path();
  return first;
}

PerScanScores read_per_scan_csv(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  if (!in || !std::getline(in, line) || line.rfind(kHeaderStart, 0) != 0)
    throw DataError(file, std::string("not a per-scan CSV of wildocc eval (its header starts '") + kHeaderStart + "')");
  PerScanScores scores;
  const std::vector<std::string> header = split_commas(line);
  scores.columns.assign(header.begin() + 2, header.end());
  for (size_t n = 2; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    const std::vector<std::string> cells = split_commas(line);
    if (cells.size() != header.size())
      throw DataError(file, "line " + std::to_string(n) + " has " + std::to_string(cells.size()) + " cells, the header " +
                                std::to_string(header.size()));
    std::vector<double> values;
    for (size_t c = 2; c < cells.size(); ++c) {
      if (cells[c].empty()) {
        values.push_back(std::nan(""));
        continue;
      }
      try {
        size_t used = 0;
        values.push_back(std::stod(cells[c], &used));
        if (used != cells[c].size()) throw std::invalid_argument(cells[c]);
      } catch (const std::exception&) {
        throw DataError(file, "line " + std::to_string(n) + ": '" + cells[c] + "' in column " + header[c] + " is not a number");
      }
    }
    scores.rows[{cells[0], cells[1]}] = std::move(values);
  }
  return scores;
}

}  // namespace wildocc
