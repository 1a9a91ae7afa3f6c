#pragma once
// Writes a sequence in the RELLIS-3D layout (SPEC §1), every file atomically.
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "core/rellis/calibration.h"
#include "core/rellis/poses.h"
#include "core/rellis/scan.h"

namespace wildocc {

// How the files are laid out: ours (everything in the sequence folder), or
// exactly as the release's zips unpack: poses.txt without its final newline,
// no camera_distortion.txt, transforms.yaml and vel2os1.yaml in another root
// (Rellis_3D/<seq>/ of the cam2lidar zip).
struct SequenceWriterLayout {
  bool release = false;
  std::filesystem::path extrinsics_folder;  // release: where transforms.yaml and vel2os1.yaml go
};

class SequenceWriter {
 public:
  explicit SequenceWriter(std::filesystem::path root, SequenceWriterLayout layout = {});
  const std::filesystem::path& root() const { return root_; }

  // `records` is the organized scan with zero records; `labels` one raw id per record.
  void write_scan(uint32_t frame, const std::vector<LidarPoint>& records, const std::vector<uint16_t>& labels) const;
  void write_image_jpeg(uint32_t frame, double stamp_seconds, const std::vector<unsigned char>& jpeg) const;
  void write_poses(const Poses& poses) const;
  void write_calibration(const Calibration& calibration) const;

 private:
  std::filesystem::path root_;
  SequenceWriterLayout layout_;
};

// Split lists at a dataset root: lines "SEQ/os1_cloud_node_kitti_bin/F.bin SEQ/…label/F.label".
struct SplitEntry {
  std::filesystem::path scan;
  std::filesystem::path label;
  int line = 0;  // in its list, from 1
};
// The entries of one split list (the release's last line has no newline).
// Throws DataError naming the file and line for a line that is not two paths.
std::vector<SplitEntry> read_split_entries(const std::filesystem::path& file);
struct Splits {
  std::vector<SplitEntry> train, val, test;
};
Splits read_splits(const std::filesystem::path& dataset_root);
// Splits a sequence's frames by the fractions of SPEC §4 (1500/250/250 of 2000).
void write_splits(const std::filesystem::path& dataset_root, const std::string& sequence_name,
                  const std::vector<uint32_t>& frames);
// The same over several sequences, in one set of lists; `final_newline`
// false writes them as the release's lidar_split zip has them.
void write_splits(const std::filesystem::path& dataset_root,
                  const std::vector<std::pair<std::string, std::vector<uint32_t>>>& sequences, bool final_newline);

}  // namespace wildocc
