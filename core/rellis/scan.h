#pragma once
// One LiDAR scan of a RELLIS-3D sequence (SPEC §1): KITTI-style .bin records
// (x y z intensity, float32 LE) and SemanticKITTI .label words.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <vector>

namespace wildocc {

struct LidarPoint {
  float x = 0, y = 0, z = 0, intensity = 0;
};
static_assert(sizeof(LidarPoint) == 16, "a .bin record is 16 bytes");

struct Scan {
  uint32_t record_count = 0;           // records in the file, zero records included
  std::vector<LidarPoint> points;      // returns only: (0,0,0,·) records are dropped
  std::vector<uint32_t> record_index;  // record of each point in the organized scan
  std::vector<uint16_t> labels;        // raw semantic id per point (low 16 bits); empty if unlabelled
  bool labelled = false;               // labels were read (labels.size() == points.size())
};

// Reads a scan, and its labels when a label file is given. Throws DataError
// naming the file for a size that is not a multiple of 16, NaN/Inf
// coordinates, or a label count different from the record count.
Scan read_scan(const std::filesystem::path& bin_file, const std::optional<std::filesystem::path>& label_file);
// The same into an existing Scan, reusing its buffers (a viewer or a pipeline
// stepping through scans avoids fresh allocations).
void read_scan_into(Scan& scan, const std::filesystem::path& bin_file,
                    const std::optional<std::filesystem::path>& label_file);

// Record count of a .bin from its size alone (no read); throws DataError.
uint32_t scan_record_count(const std::filesystem::path& bin_file);

// Writes an organized scan: `records` holds every record, zero records
// included; `labels` (raw ids, instance 0) is empty or one per record.
void write_scan(const std::filesystem::path& bin_file, const std::vector<LidarPoint>& records);
void write_labels(const std::filesystem::path& label_file, const std::vector<uint16_t>& labels);

}  // namespace wildocc
