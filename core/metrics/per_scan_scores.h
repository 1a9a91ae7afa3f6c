#pragma once
// The rows `wildocc eval --per-scan F.csv` writes (evaluate.h, per_scan_csv),
// read back: the studio's scan list shows each scan's figures when such a
// CSV lies in the labels folder (docs/evaluation.md, "Per scan").
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace wildocc {

struct PerScanScores {
  std::vector<std::string> columns;  // after sequence and stem
  // (sequence, stem) → one value a column, NaN where the cell is empty.
  std::map<std::pair<std::string, std::string>, std::vector<double>> rows;

  // The value of `column` for a scan; nullopt when the column, the scan or
  // the value is missing. A row with an empty sequence matches any.
  std::optional<double> value(const std::string& sequence, const std::string& stem, const std::string& column) const;
  // "mIoU 82.1 · RayIoU 94.0": the first variant's mIoU and RayIoU, in
  // percent; empty when the scan has neither.
  std::string summary(const std::string& sequence, const std::string& stem) const;
};

// The folder's per-scan CSV: per_scan.csv if it is one, else the first (by
// name) *.csv whose header starts "sequence,stem,"; nullopt when none.
std::optional<std::filesystem::path> find_per_scan_csv(const std::filesystem::path& folder);
// Throws DataError for a file that is not such a CSV or has a malformed row.
PerScanScores read_per_scan_csv(const std::filesystem::path& file);

}  // namespace wildocc
