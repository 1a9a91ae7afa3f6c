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

Sequence Sequence::open(const fs::path& root, const Ontology& ontology, const SequenceOpenOptions& options) {
  if (!fs::is_directory(root)) throw DataError(root, "sequence folder does not exist");
  Sequence seq;
  seq.root_ = root;
  seq.ontology_ = &ontology;
  seq.options_ = options;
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

std::vector<fs::path> Sequence::calibration_folders() const {
  std::vector<fs::path> folders{root_};
  const fs::path absolute = fs::absolute(root_).lexically_normal();
  const fs::path dataset = (absolute.has_filename() ? absolute : absolute.parent_path()).parent_path();
  const std::string name = (absolute.has_filename() ? absolute : absolute.parent_path()).filename().string();
  // The release's cam2lidar zip unpacks to Rellis_3D/, the others to Rellis-3D/.
  for (const char* sibling : {"Rellis_3D", "Rellis-3D"})
    if (dataset.filename() != sibling) folders.push_back(dataset.parent_path() / sibling / name);
  for (const fs::path& extra : options_.calib_roots) folders.push_back(extra / name);
  return folders;
}

// Looks for `file` in every calibration folder; the first one found is used.
// A malformed first file, or a later one with other values, is a problem
// naming what it disables; none at all is a problem too (or a note when
// `disables` is empty: nothing needs the value).
template <typename T, typename Read, typename Same>
std::optional<T> Sequence::find_calibration(const char* file, const char* key, const std::string& disables, Read read,
                                            Same same) {
  std::optional<T> used;
  fs::path used_path;
  bool malformed = false;
  for (const fs::path& folder : calibration_folders()) {
    const fs::path candidate = folder / file;
    if (!fs::exists(candidate)) continue;
    std::optional<T> value;
    try {
      value = read(candidate);
    } catch (const DataError& e) {
      problems_.push_back(std::string(e.what()) + (disables.empty() ? "" : ": " + disables + " disabled"));
      if (used_path.empty()) {
        used_path = candidate;
        malformed = true;
      }
      continue;
    }
    if (used_path.empty()) {
      used = value;
      used_path = candidate;
    } else if (used && !same(*used, *value)) {
      problems_.push_back(candidate.string() + ": " + key + " differs from " + used_path.string() + " (which is used)");
    } else if (used) {
      notes_.push_back(candidate.string() + ": the same " + key + " as " + used_path.string());
    }
  }
  if (malformed) return std::nullopt;
  if (!used) {
    std::string searched;
    for (const fs::path& folder : calibration_folders()) searched += (searched.empty() ? "" : ", ") + folder.string();
    const std::string message = std::string(file) + " not found (looked in " + searched + ")";
    if (disables.empty()) notes_.push_back(message);
    else problems_.push_back(message + ": " + disables + " disabled");
    return std::nullopt;
  }
  calibration_.sources[key] = used_path;
  return used;
}

void Sequence::read_calibration() {
  const std::string camera_users = "camera overlay and OFFOcc's camera and fusion branches";
  auto same_transform = [](const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
    return (a.matrix() - b.matrix()).norm() < 1e-9;
  };
  auto same_camera = [](const CameraModel& a, const CameraModel& b) {
    return a.fx == b.fx && a.fy == b.fy && a.cx == b.cx && a.cy == b.cy && a.distortion == b.distortion;
  };
  const auto camera = find_calibration<CameraModel>(
      layout::kCameraInfo, "camera_info", camera_users,
      [](const fs::path& info) {
        const fs::path distortion = info.parent_path() / layout::kCameraDistortion;
        return read_camera_info(info, fs::exists(distortion) ? std::optional<fs::path>(distortion) : std::nullopt);
      },
      same_camera);
  if (camera) {
    calibration_.camera = *camera;
    calibration_.has_camera_info = true;
    const fs::path distortion = calibration_.sources["camera_info"].parent_path() / layout::kCameraDistortion;
    if (fs::exists(distortion)) calibration_.sources["camera_distortion"] = distortion;
    // camera_info.txt holds no image size: take it from the first image.
    for (size_t i = 0; i < frames_.size(); ++i)
      if (auto image = image_path(i)) {
        if (auto size = jpeg_size(*image)) {
          std::tie(calibration_.camera.width, calibration_.camera.height) = *size;
          calibration_.has_image_size = true;
        }
        break;
      }
  }
  if (const auto t = find_calibration<Eigen::Isometry3d>(
          layout::kCameraTransform, "camera_to_lidar", camera_users,
          [](const fs::path& f) { return read_transform_yaml(f, layout::kCameraTransformKey); }, same_transform)) {
    calibration_.camera_to_lidar = *t;
    calibration_.has_camera_transform = true;
  }
  // Nothing in WildOcc reads the Velodyne scans; calib.txt only for its Tr,
  // which must be identity (check_kitti_tr_is_identity says why).
  if (const auto t = find_calibration<Eigen::Isometry3d>(
          layout::kVelodyneTransform, "velodyne_to_lidar", "",
          [](const fs::path& f) { return read_transform_yaml(f, layout::kVelodyneTransformKey); }, same_transform)) {
    calibration_.velodyne_to_lidar = *t;
    calibration_.has_velodyne_transform = true;
  }
  using Kitti = std::map<std::string, std::array<double, 12>>;
  if (const auto k = find_calibration<Kitti>(
          layout::kKittiCalib, "kitti_calib", "", [](const fs::path& f) { return read_kitti_calib(f); },
          [](const Kitti& a, const Kitti& b) { return a == b; })) {
    calibration_.kitti = *k;
    check_kitti_tr_is_identity(calibration_.kitti, calibration_.sources["kitti_calib"]);
  }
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
