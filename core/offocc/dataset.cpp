#include "core/offocc/dataset.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>

#include "core/common/error.h"
#include "core/formats/labels_folder.h"
#include "core/formats/occupancy_io.h"
#include "core/rellis/dataset.h"
#include "core/ontology/ontology.h"
#include "core/rellis/layout.h"
#include "core/rellis/projection.h"
#include "core/rellis/sequence.h"
#include "core/rellis/sequence_writer.h"

namespace wildocc {
namespace fs = std::filesystem;

std::vector<DataSource> DataSource::parse_all(const std::string& text, const SequenceOpenOptions& options) {
  std::string input = text, labels;
  if (const auto colon = text.find(':'); colon != std::string::npos) {
    input = text.substr(0, colon);
    labels = text.substr(colon + 1);
    // The older form SEQ:LABELS@split puts the split after the labels.
    if (const auto at = labels.rfind('@'); at != std::string::npos && input.find('@') == std::string::npos &&
                                           !fs::exists(labels)) {
      input += labels.substr(at);
      labels = labels.substr(0, at);
    }
    if (labels.empty()) throw Error("'" + text + "': nothing after ':' (the labels folder)");
  }
  const DatasetSelection d = select_dataset(input, options);
  std::vector<DataSource> sources;
  for (const SequenceSelection& s : d.sequences) {
    DataSource source;
    source.sequence = s.folder;
    source.frames = s.frames;
    source.open_options = options;
    source.name = s.name;
    source.from_root = d.whole_root;
    if (!labels.empty()) {
      fs::path folder = d.whole_root ? fs::path(labels) / s.name : fs::path(labels);
      if (!fs::is_directory(folder)) throw DataError(folder, "labels folder does not exist (for sequence " + s.name + ")");
      source.labels = folder;
      source.labels_format = read_labels_folder(folder).format.value_or(OccupancyFormat::WildOcc);
    }
    sources.push_back(std::move(source));
  }
  return sources;
}

DataSource DataSource::parse(const std::string& text) {
  auto all = parse_all(text);
  if (all.size() != 1) throw Error("'" + text + "' selects " + std::to_string(all.size()) + " sequences; name one");
  return std::move(all.front());
}

namespace {
GridSpec coarser(const GridSpec& grid, int stride) {
  GridSpec v = grid;
  v.voxel_size *= stride;
  for (auto& d : v.dims) d /= stride;
  return v;
}
}  // namespace

GridSpec model_grid_of_labels(const fs::path& labels) {
  const LabelsFolder folder = read_labels_folder(labels);
  if (folder.format == OccupancyFormat::WildOccV1 || !folder.grid) return GridSpec::paper_default();
  return *folder.grid;
}

GridSpec model_grid_of(const std::vector<DataSource>& sources) {
  for (const auto& s : sources)
    if (s.labels) return model_grid_of_labels(*s.labels);
  return GridSpec::paper_default();
}

OffoccDataset::OffoccDataset(const std::vector<DataSource>& sources, const OffoccConfig& config, const GridSpec& grid)
    : config_(config), grid_(grid), volume_(coarser(grid, config.volume_stride)), sources_(sources) {
  if (std::array<int, 3>{grid.dims[0], grid.dims[1], grid.dims[2]} != config.grid)
    throw Error("the grid " + grid.describe() + " differs from the model's grid");
  for (size_t s = 0; s < sources.size(); ++s) {
    sequences_.push_back(std::make_unique<Sequence>(Sequence::open(sources[s].sequence, Ontology::default_ontology(),
                                                                   sources[s].open_options)));
    const Sequence& seq = *sequences_.back();
    labels_readers_.push_back(sources[s].labels ? std::optional(folder_grid_reader(*sources[s].labels, sources[s].labels_format,
                                                                                   grid, "the model's grid"))
                                                : std::nullopt);
    frustums_.push_back(std::make_shared<const std::vector<int64_t>>(frustum_voxels(seq, config, volume_)));
    for (size_t i = 0; i < seq.size(); ++i) {
      if (sources[s].frames && !sources[s].frames->count(seq.frame(i))) continue;
      if (!seq.image_path(i)) continue;  // every frame needs its image
      if (sources[s].labels && !fs::exists(*sources[s].labels / (layout::frame_name(seq.frame(i)) + ".npy"))) continue;
      items_.emplace_back(s, i);
    }
  }
  if (items_.empty()) throw Error("no scans with an image (and labels) in the given sequences");
}

OffoccDataset::~OffoccDataset() = default;

const Sequence& OffoccDataset::sequence_of(size_t i) const { return *sequences_[items_[i].first]; }

std::vector<int64_t> frustum_voxels(const Sequence& seq, const OffoccConfig& config, const GridSpec& volume) {
  // Every OFFOcc sample carries the camera image and its depth target.
  if (!seq.calibration().camera_ready())
    throw DataError(seq.root(), seq.calibration().camera_missing() + ": OFFOcc needs the camera calibration (wildocc info lists where it was looked for)");
  const CameraModel& camera = seq.calibration().camera;
  const Eigen::Isometry3d ego_from_camera = volume.sensor_to_ego * seq.calibration().camera_to_lidar;
  const int bins = config.depth_bins(), hf = config.feature_height(), wf = config.feature_width();
  std::vector<int64_t> out(static_cast<size_t>(bins) * hf * wf, -1);
  for (int v = 0; v < hf; ++v)
    for (int u = 0; u < wf; ++u) {
      // The feature pixel's centre in the camera's own pixels.
      const double uc = (u + 0.5) * camera.width / wf - 0.5, vc = (v + 0.5) * camera.height / hf - 0.5;
      const Eigen::Vector3d ray = camera.ray(uc, vc);
      for (int d = 0; d < bins; ++d) {
        const double depth = config.depth_min + (d + 0.5) * config.depth_step;
        const Eigen::Vector3d p = ego_from_camera * (ray * (depth / ray.z()));
        if (const auto voxel = volume.voxel_of(p))
          out[(static_cast<size_t>(d) * hf + v) * wf + u] =
              static_cast<int64_t>(volume.linear_index((*voxel)[0], (*voxel)[1], (*voxel)[2]));
      }
    }
  return out;
}

void complete_depth(std::vector<float>& depth, int rows, int cols, double max_depth) {
  if (rows <= 0 || cols <= 0) return;  // nothing to complete (OpenCV refuses an empty image)
  // Work on inverted depth so that dilation prefers near surfaces (Ku 2018).
  cv::Mat d(rows, cols, CV_32F, depth.data());
  cv::Mat inv = cv::Mat::zeros(rows, cols, CV_32F);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      if (const float z = d.at<float>(r, c); z > 0) inv.at<float>(r, c) = static_cast<float>(max_depth - z);
  const cv::Mat diamond = (cv::Mat_<uchar>(5, 5) << 0, 0, 1, 0, 0, 0, 1, 1, 1, 0, 1, 1, 1, 1, 1, 0, 1, 1, 1, 0, 0, 0, 1, 0, 0);
  cv::dilate(inv, inv, diamond);
  cv::morphologyEx(inv, inv, cv::MORPH_CLOSE, cv::getStructuringElement(cv::MORPH_ELLIPSE, {5, 5}));
  cv::Mat wide;
  cv::dilate(inv, wide, cv::getStructuringElement(cv::MORPH_RECT, {7, 7}));
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      float& z = inv.at<float>(r, c);
      if (z <= 0) z = wide.at<float>(r, c);  // fill the remaining holes from a wider neighbourhood
      d.at<float>(r, c) = z > 0 ? static_cast<float>(max_depth - z) : 0.0f;
    }
}

// The sweeps up to this scan, in this scan's ego frame, voxelized.
std::vector<float> OffoccDataset::lidar_voxels(size_t source, size_t scan) const {
  const Sequence& seq = *sequences_[source];
  const std::array<int, 3> g = config_.grid;
  const size_t voxels = static_cast<size_t>(g[0]) * g[1] * g[2];
  std::vector<float> lidar(4 * voxels, 0.0f);
  std::vector<float> count(voxels, 0), intensity(voxels, 0), height(voxels, 0);
  const Eigen::Isometry3d ego_from_world = grid_.sensor_to_ego * seq.poses()[scan].inverse();
  const size_t first = scan + 1 >= static_cast<size_t>(config_.sweeps) ? scan + 1 - config_.sweeps : 0;
  Scan points;
  for (size_t j = first; j <= scan; ++j) {
    seq.load_scan_into(j, points);
    const Eigen::Isometry3d ego_from_sweep = ego_from_world * seq.poses()[j];
    for (const auto& p : points.points) {
      const Eigen::Vector3d e = ego_from_sweep * Eigen::Vector3d(p.x, p.y, p.z);
      const auto v = grid_.voxel_of(e);
      if (!v) continue;
      const size_t i = grid_.linear_index((*v)[0], (*v)[1], (*v)[2]);
      count[i] += 1;
      intensity[i] += p.intensity;
      height[i] += static_cast<float>((e.z() - (grid_.min.z() + (*v)[2] * grid_.voxel_size)) / grid_.voxel_size);
    }
  }
  for (size_t i = 0; i < voxels; ++i)
    if (count[i] > 0) {
      lidar[i] = 1.0f;
      lidar[voxels + i] = intensity[i] / count[i];
      lidar[2 * voxels + i] = height[i] / count[i];
      lidar[3 * voxels + i] = std::log1p(count[i]) / 3.0f;
    }
  return lidar;
}

FrameArrays OffoccDataset::frame(size_t source, size_t scan) const {
  const Sequence& seq = *sequences_[source];
  FrameArrays f;
  f.frustum = frustums_[source];
  f.lidar = lidar_voxels(source, scan);
  // Image: resized, RGB, ImageNet-normalized.
  const int h = config_.image_height, w = config_.image_width;
  f.image.assign(3 * static_cast<size_t>(h) * w, 0.0f);
  if (const auto path = seq.image_path(scan)) {
    cv::Mat bgr = cv::imread(path->string(), cv::IMREAD_COLOR);
    if (bgr.empty()) throw DataError(*path, "cannot read the image");
    cv::resize(bgr, bgr, {w, h}, 0, 0, cv::INTER_AREA);
    const float mean[3] = {0.485f, 0.456f, 0.406f}, stdev[3] = {0.229f, 0.224f, 0.225f};
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const cv::Vec3b px = bgr.at<cv::Vec3b>(y, x);
        for (int c = 0; c < 3; ++c)
          f.image[(static_cast<size_t>(c) * h + y) * w + x] = (px[2 - c] / 255.0f - mean[c]) / stdev[c];
      }
  }
  f.depth = depth_target(source, scan);
  return f;
}

// This scan's points in the image, nearest per feature pixel, completed.
std::vector<float> OffoccDataset::depth_target(size_t source, size_t scan) const {
  const Sequence& seq = *sequences_[source];
  const int hf = config_.feature_height(), wf = config_.feature_width();
  std::vector<float> depth(static_cast<size_t>(hf) * wf, 0.0f);
  Scan points;
  seq.load_scan_into(scan, points);
  const CameraModel& camera = seq.calibration().camera;
  for (const ImagePoint& p : project_scan(points, seq.calibration())) {
    const int u = static_cast<int>((p.u + 0.5) * wf / camera.width), v = static_cast<int>((p.v + 0.5) * hf / camera.height);
    if (u < 0 || v < 0 || u >= wf || v >= hf || p.depth < config_.depth_min || p.depth >= config_.depth_max) continue;
    float& d = depth[static_cast<size_t>(v) * wf + u];
    if (d == 0 || p.depth < d) d = p.depth;
  }
  complete_depth(depth, hf, wf, config_.depth_max);
  return depth;
}

std::vector<int64_t> OffoccDataset::warp(size_t source, size_t current, size_t previous) const {
  const Sequence& seq = *sequences_[source];
  const Eigen::Isometry3d prev_from_cur = (seq.poses()[previous] * grid_.sensor_to_ego.inverse()).inverse() *
                                          (seq.poses()[current] * grid_.sensor_to_ego.inverse());
  std::vector<int64_t> out(static_cast<size_t>(volume_.voxel_count()), -1);
  for (int i = 0; i < volume_.dims[0]; ++i)
    for (int j = 0; j < volume_.dims[1]; ++j)
      for (int k = 0; k < volume_.dims[2]; ++k)
        if (const auto v = volume_.voxel_of(prev_from_cur * volume_.center(i, j, k)))
          out[volume_.linear_index(i, j, k)] = static_cast<int64_t>(volume_.linear_index((*v)[0], (*v)[1], (*v)[2]));
  return out;
}

OffoccSample OffoccDataset::get(size_t i, bool with_previous) const {
  const auto [source, scan] = items_[i];
  OffoccSample s;
  s.sequence = source;
  s.scan = scan;
  s.current = frame(source, scan);
  if (with_previous && config_.temporal)
    for (int f = 1; f <= config_.temporal_frames; ++f) {
      const size_t back = static_cast<size_t>(f * config_.temporal_spacing);
      const size_t prev = scan >= back ? scan - back : 0;  // the sequence's start repeats its first frame
      s.previous.push_back(frame(source, prev));
      s.warp.push_back(warp(source, scan, prev));
    }
  s.labels = labels_of(i);
  return s;
}

std::vector<float> OffoccDataset::lidar_input(size_t i) const { return lidar_voxels(items_[i].first, items_[i].second); }

std::vector<float> OffoccDataset::depth_target_of(size_t i) const { return depth_target(items_[i].first, items_[i].second); }

std::vector<uint8_t> OffoccDataset::labels_of(size_t i) const {
  const auto [source, scan] = items_[i];
  const auto& labels = sources_[source].labels;
  if (!labels) return {};
  const Sequence& seq = *sequences_[source];
  const fs::path file = *labels / (layout::frame_name(seq.frame(scan)) + ".npy");
  return labels_readers_[source]->read(file, sources_[source].labels_format, seq.ontology()).labels();
}

std::vector<double> OffoccDataset::class_frequency(size_t scans) const {
  std::vector<double> counts(static_cast<size_t>(config_.num_classes), 0.0);
  const size_t step = std::max<size_t>(1, items_.size() / std::max<size_t>(1, scans));
  for (size_t i = 0; i < items_.size(); i += step) {
    const auto [source, scan] = items_[i];
    const auto& labels = sources_[source].labels;
    if (!labels) continue;
    const Sequence& seq = *sequences_[source];
    const auto grid = labels_readers_[source]->read(*labels / (layout::frame_name(seq.frame(scan)) + ".npy"),
                                                    sources_[source].labels_format, seq.ontology());
    for (uint8_t l : grid.labels())
      if (l < counts.size()) counts[l] += 1;
  }
  return counts;
}

}  // namespace wildocc
