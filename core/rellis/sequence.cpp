#include "core/rellis/sequence.h"

#include <algorithm>
#include <charconv>
#include <unordered_map>

#include "core/common/error.h"
#include "core/ontology/ontology.h"
#include "core/rellis/jpeg_size.h"
#include "core/rellis/layout.h"

namespace wildocc {
namespace fs = std::filesystem;

namespace {

// Numeric stem of a file name ("000123.bin" → 123); empty if not numeric.
std::optional<uint32_t> parse_frame(std::string_view digits) {
  if (digits.empty() || digits.size() > 9) return std::nullopt;
  uint32_t value = 0;
  auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (ec != std::errc() || ptr != digits.data() + digits.size()) return std::nullopt;
  return value;
}

// frame number → file name, for regular files with the given extension.
std::unordered_map<uint32_t, std::string> list_numbered(const fs::path& dir, const std::string& extension) {
  std::unordered_map<uint32_t, std::string> files;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const auto name = entry.path().filename().string();
    if (entry.path().extension() != extension) continue;
    if (auto frame = parse_frame(entry.path().stem().string())) files.emplace(*frame, name);
  }
  if (ec) throw DataError(dir, "cannot list folder: " + ec.message());
  return files;
}

}  // namespace

Sequence Sequence::open(const fs::path& root) { return open(root, Ontology::default_ontology()); }

Sequence Sequence::open(const fs::path& root, const Ontology& ontology) {
  if (!fs::is_directory(root)) throw DataError(root, "sequence folder does not exist");
  Sequence seq;
  seq.root_ = root;
  seq.ontology_ = &ontology;
  seq.list_scans();
  seq.list_labels();
  seq.list_images();
  const fs::path poses_file = root / layout::kPoses;
  if (!fs::exists(poses_file)) throw DataError(poses_file, "missing (one pose per scan is required)");
  seq.poses_ = read_poses(poses_file);
  if (seq.poses_.size() != seq.frames_.size())
    throw DataError(poses_file, std::to_string(seq.poses_.size()) + " poses for " + std::to_string(seq.frames_.size()) +
                                    " scans in " + layout::kScansDir);
  seq.read_calibration();
  return seq;
}

void Sequence::list_scans() {
  const fs::path dir = root_ / layout::kScansDir;
  if (!fs::is_directory(dir)) throw DataError(dir, "scans folder is missing");
  auto files = list_numbered(dir, ".bin");
  frames_.reserve(files.size());
  for (const auto& [frame, name] : files) frames_.push_back(frame);
  std::sort(frames_.begin(), frames_.end());
  scan_files_.reserve(frames_.size());
  for (uint32_t frame : frames_) scan_files_.push_back(std::move(files[frame]));
}

void Sequence::list_labels() {
  const fs::path dir = root_ / layout::kLabelsDir;
  has_labels_dir_ = fs::is_directory(dir);
  if (!has_labels_dir_) {
    problems_.push_back(dir.string() + ": no labels folder (scans are unlabelled)");
    return;
  }
  auto files = list_numbered(dir, ".label");
  label_files_.resize(frames_.size());
  size_t missing = 0;
  for (size_t i = 0; i < frames_.size(); ++i) {
    auto it = files.find(frames_[i]);
    if (it == files.end()) {
      if (missing++ < 5) problems_.push_back((dir / (layout::frame_name(frames_[i]) + ".label")).string() + ": missing");
    } else {
      label_files_[i] = it->second;
    }
  }
  if (missing > 5) problems_.push_back(std::to_string(missing) + " label files missing in all");
}

void Sequence::list_images() {
  const fs::path dir = root_ / layout::kImagesDir;
  image_files_.assign(frames_.size(), {});
  if (!fs::is_directory(dir)) return;
  std::unordered_map<uint32_t, std::string> by_frame;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (!name.starts_with("frame")) continue;
    const auto dash = name.find('-');
    if (auto frame = parse_frame(std::string_view(name).substr(5, dash == std::string::npos ? 0 : dash - 5)))
      by_frame.emplace(*frame, name);
  }
  for (size_t i = 0; i < frames_.size(); ++i)
    if (auto it = by_frame.find(frames_[i]); it != by_frame.end()) image_files_[i] = it->second;
}

void Sequence::read_calibration() {
  const fs::path info = root_ / layout::kCameraInfo;
  if (fs::exists(info)) {
    const fs::path distortion = root_ / layout::kCameraDistortion;
    calibration_.camera =
        read_camera_info(info, fs::exists(distortion) ? std::optional<fs::path>(distortion) : std::nullopt);
    calibration_.has_camera_info = true;
    // camera_info.txt holds no image size: take it from the first image.
    for (size_t i = 0; i < frames_.size(); ++i)
      if (auto image = image_path(i)) {
        if (auto size = jpeg_size(*image)) std::tie(calibration_.camera.width, calibration_.camera.height) = *size;
        break;
      }
  }
  if (const fs::path t = root_ / layout::kCameraTransform; fs::exists(t)) {
    calibration_.camera_to_lidar = read_transform_yaml(t, layout::kCameraTransformKey);
    calibration_.has_camera_transform = true;
  }
  if (const fs::path t = root_ / layout::kVelodyneTransform; fs::exists(t)) {
    calibration_.velodyne_to_lidar = read_transform_yaml(t, layout::kVelodyneTransformKey);
    calibration_.has_velodyne_transform = true;
  }
  if (const fs::path calib = root_ / layout::kKittiCalib; fs::exists(calib)) calibration_.kitti = read_kitti_calib(calib);
}

std::optional<size_t> Sequence::index_of_frame(uint32_t frame) const {
  auto it = std::lower_bound(frames_.begin(), frames_.end(), frame);
  if (it == frames_.end() || *it != frame) return std::nullopt;
  return static_cast<size_t>(it - frames_.begin());
}

fs::path Sequence::scan_path(size_t i) const { return root_ / layout::kScansDir / scan_files_.at(i); }

std::optional<fs::path> Sequence::label_path(size_t i) const {
  if (!has_labels_dir_) return std::nullopt;
  if (label_files_.at(i).empty()) return root_ / layout::kLabelsDir / (layout::frame_name(frames_[i]) + ".label");
  return root_ / layout::kLabelsDir / label_files_[i];
}

std::optional<fs::path> Sequence::image_path(size_t i) const {
  if (image_files_.at(i).empty()) return std::nullopt;
  return root_ / layout::kImagesDir / image_files_[i];
}

size_t Sequence::image_count() const {
  return static_cast<size_t>(std::count_if(image_files_.begin(), image_files_.end(), [](auto& s) { return !s.empty(); }));
}

Scan Sequence::load_scan(size_t i) const {
  Scan scan;
  load_scan_into(i, scan);
  return scan;
}

void Sequence::load_scan_into(size_t i, Scan& scan) const {
  const auto labels = label_path(i);
  if (labels && !fs::exists(*labels)) throw DataError(*labels, "missing label file for " + scan_files_.at(i));
  read_scan_into(scan, scan_path(i), labels);
  for (size_t p = 0; p < scan.labels.size(); ++p)
    if (!ontology_->is_known_raw(scan.labels[p]))
      throw DataError(*labels, "record " + std::to_string(scan.record_index[p]) + " has class id " +
                                   std::to_string(scan.labels[p]) + ", unknown to ontology " + ontology_->name());
}

}  // namespace wildocc
