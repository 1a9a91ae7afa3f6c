#include "core/rellis/sequence_writer.h"

#include <fstream>
#include <sstream>

#include "core/common/atomic_file.h"
#include "core/common/error.h"
#include "core/rellis/layout.h"

namespace wildocc {
namespace fs = std::filesystem;

SequenceWriter::SequenceWriter(fs::path root, SequenceWriterLayout layout)
    : root_(std::move(root)), layout_(std::move(layout)) {
  for (const char* dir : {layout::kScansDir, layout::kLabelsDir, layout::kImagesDir}) {
    std::error_code ec;
    fs::create_directories(root_ / dir, ec);
    if (ec) throw DataError(root_ / dir, "cannot create folder: " + ec.message());
  }
}

void SequenceWriter::write_scan(uint32_t frame, const std::vector<LidarPoint>& records,
                                const std::vector<uint16_t>& labels) const {
  if (labels.size() != records.size())
    throw Error("write_scan: " + std::to_string(labels.size()) + " labels for " + std::to_string(records.size()) +
                " records");
  const std::string name = layout::frame_name(frame);
  wildocc::write_scan(root_ / layout::kScansDir / (name + ".bin"), records);
  write_labels(root_ / layout::kLabelsDir / (name + ".label"), labels);
}

void SequenceWriter::write_image_jpeg(uint32_t frame, double stamp_seconds, const std::vector<unsigned char>& jpeg) const {
  write_file_atomically(root_ / layout::kImagesDir / layout::image_name(frame, stamp_seconds),
                        std::string_view(reinterpret_cast<const char*>(jpeg.data()), jpeg.size()));
}

void SequenceWriter::write_poses(const Poses& poses) const {
  wildocc::write_poses(root_ / layout::kPoses, poses, !layout_.release);
}

void SequenceWriter::write_calibration(const Calibration& calibration) const {
  write_camera_info(root_ / layout::kCameraInfo, layout_.release ? fs::path() : root_ / layout::kCameraDistortion,
                    calibration.camera);
  const fs::path extrinsics = layout_.release ? layout_.extrinsics_folder : root_;
  write_transform_yaml(extrinsics / layout::kCameraTransform, layout::kCameraTransformKey, calibration.camera_to_lidar);
  write_transform_yaml(extrinsics / layout::kVelodyneTransform, layout::kVelodyneTransformKey, calibration.velodyne_to_lidar);
  write_kitti_calib(root_ / layout::kKittiCalib);
}

std::vector<SplitEntry> read_split_entries(const fs::path& file) {
  std::istringstream in(read_file(file));
  std::vector<SplitEntry> entries;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {  // getline returns a last line without its newline too
    ++number;
    std::istringstream fields(line);
    std::string scan, label, extra;
    if (!(fields >> scan)) continue;
    if (!(fields >> label) || (fields >> extra))
      throw DataError(file, "line " + std::to_string(number) + ": expected 'SEQ/" + layout::kScansDir +
                                "/NNNNNN.bin SEQ/" + layout::kLabelsDir + "/NNNNNN.label', got '" + line + "'");
    entries.push_back({scan, label, number});
  }
  return entries;
}

Splits read_splits(const fs::path& dataset_root) {
  Splits splits;
  std::vector<SplitEntry>* targets[3] = {&splits.train, &splits.val, &splits.test};
  for (int s = 0; s < 3; ++s) {
    const fs::path file = dataset_root / layout::kSplitFiles[s];
    if (fs::exists(file)) *targets[s] = read_split_entries(file);
  }
  return splits;
}

void write_splits(const fs::path& dataset_root, const std::string& sequence_name, const std::vector<uint32_t>& frames) {
  write_splits(dataset_root, {{sequence_name, frames}}, true);
}

void write_splits(const fs::path& dataset_root, const std::vector<std::pair<std::string, std::vector<uint32_t>>>& sequences,
                  bool final_newline) {
  std::string lists[3];
  for (const auto& [sequence_name, frames] : sequences) {
    const size_t n = frames.size();
    const size_t train_end = n * 1500 / 2000, val_end = n * 1750 / 2000;
    for (size_t i = 0; i < n; ++i) {
      const std::string name = layout::frame_name(frames[i]);
      const int s = i < train_end ? 0 : (i < val_end ? 1 : 2);
      lists[s] += sequence_name + "/" + layout::kScansDir + "/" + name + ".bin " + sequence_name + "/" +
                  layout::kLabelsDir + "/" + name + ".label\n";
    }
  }
  for (int s = 0; s < 3; ++s) {
    if (!final_newline && !lists[s].empty()) lists[s].pop_back();
    write_file_atomically(dataset_root / layout::kSplitFiles[s], lists[s]);
  }
}

}  // namespace wildocc
