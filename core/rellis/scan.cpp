#include "core/rellis/scan.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>

#include "core/common/atomic_file.h"
#include "core/common/error.h"

namespace wildocc {
namespace fs = std::filesystem;

namespace {

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

uint64_t file_size_or_throw(const fs::path& file) {
  std::error_code ec;
  auto size = fs::file_size(file, ec);
  if (ec) throw DataError(file, "cannot read file size: " + ec.message());
  return size;
}

template <typename T>
std::vector<T> read_array(const fs::path& file, size_t count) {
  std::vector<T> data(count);
  std::unique_ptr<std::FILE, FileCloser> f(std::fopen(file.c_str(), "rb"));
  if (!f) throw DataError(file, "cannot open file");
  if (count && std::fread(data.data(), sizeof(T), count, f.get()) != count)
    throw DataError(file, "short read");
  return data;
}

bool is_zero_record(const LidarPoint& p) { return p.x == 0.0f && p.y == 0.0f && p.z == 0.0f; }

}  // namespace

uint32_t scan_record_count(const fs::path& bin_file) {
  const uint64_t size = file_size_or_throw(bin_file);
  if (size % sizeof(LidarPoint) != 0)
    throw DataError(bin_file, "size " + std::to_string(size) + " bytes is not a multiple of 16 (x y z intensity float32)");
  return static_cast<uint32_t>(size / sizeof(LidarPoint));
}

Scan read_scan(const fs::path& bin_file, const std::optional<fs::path>& label_file) {
  Scan scan;
  scan.record_count = scan_record_count(bin_file);
  const auto records = read_array<LidarPoint>(bin_file, scan.record_count);
  std::vector<uint32_t> words;
  if (label_file) {
    const uint64_t size = file_size_or_throw(*label_file);
    if (size % 4 != 0) throw DataError(*label_file, "size " + std::to_string(size) + " is not a multiple of 4 (uint32 labels)");
    if (size / 4 != scan.record_count)
      throw DataError(*label_file, std::to_string(size / 4) + " labels for " + std::to_string(scan.record_count) +
                                       " records in " + bin_file.filename().string());
    words = read_array<uint32_t>(*label_file, scan.record_count);
    scan.labelled = true;
  }
  scan.points.reserve(records.size());
  scan.record_index.reserve(records.size());
  if (label_file) scan.labels.reserve(records.size());
  for (uint32_t r = 0; r < scan.record_count; ++r) {
    const LidarPoint& p = records[r];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z) || !std::isfinite(p.intensity))
      throw DataError(bin_file, "record " + std::to_string(r) + " has a NaN or infinite value");
    if (is_zero_record(p)) continue;
    scan.points.push_back(p);
    scan.record_index.push_back(r);
    if (label_file) scan.labels.push_back(static_cast<uint16_t>(words[r] & 0xFFFFu));
  }
  return scan;
}

void write_scan(const fs::path& bin_file, const std::vector<LidarPoint>& records) {
  write_file_atomically(bin_file, std::string_view(reinterpret_cast<const char*>(records.data()),
                                                        records.size() * sizeof(LidarPoint)));
}

void write_labels(const fs::path& label_file, const std::vector<uint16_t>& labels) {
  std::vector<uint32_t> words(labels.begin(), labels.end());
  write_file_atomically(label_file, std::string_view(reinterpret_cast<const char*>(words.data()),
                                                          words.size() * sizeof(uint32_t)));
}

}  // namespace wildocc
