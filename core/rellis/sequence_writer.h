#pragma once
// Writes a sequence in the RELLIS-3D layout (SPEC §1), every file atomically.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/rellis/calibration.h"
#include "core/rellis/poses.h"
#include "core/rellis/scan.h"

namespace wildocc {

class SequenceWriter {
 public:
  explicit SequenceWriter(std::filesystem::path root);
  const std::filesystem::path& root() const { return root_; }

  // `records` is the organized scan with zero records; `labels` one raw id per record.
  void write_scan(uint32_t frame, const std::vector<LidarPoint>& records, const std::vector<uint16_t>& labels) const;
  void write_image_jpeg(uint32_t frame, double stamp_seconds, const std::vector<unsigned char>& jpeg) const;
  void write_poses(const Poses& poses) const;
  void write_calibration(const Calibration& calibration) const;

 private:
  std::filesystem::path root_;
};

// Split lists at a dataset root: lines "SEQ/os1_cloud_node_kitti_bin/F.bin SEQ/…label/F.label".
struct SplitEntry {
  std::filesystem::path scan;
  std::filesystem::path label;
};
struct Splits {
  std::vector<SplitEntry> train, val, test;
};
Splits read_splits(const std::filesystem::path& dataset_root);
// Splits a sequence's frames by the fractions of SPEC §4 (1500/250/250 of 2000).
void write_splits(const std::filesystem::path& dataset_root, const std::string& sequence_name,
                  const std::vector<uint32_t>& frames);

}  // namespace wildocc
