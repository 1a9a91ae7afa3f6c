#include "core/synth/synth_sequence.h"

#include <chrono>
#include <sstream>

#include "core/common/atomic_file.h"
#include "core/common/error.h"
#include "core/formats/labels_folder.h"
#include "core/common/progress.h"
#include "core/formats/occupancy_io.h"
#include "core/ontology/ontology.h"
#include "core/pipeline/camera_masks.h"
#include "core/pipeline/lidar_masks.h"
#include "core/rellis/layout.h"
#include "core/rellis/sequence_writer.h"
#include "core/synth/camera_render.h"
#include "core/synth/truth.h"

namespace wildocc::synth {
namespace fs = std::filesystem;

namespace {

constexpr double kFirstStamp = 1581624652.0;  // a RELLIS-like epoch for image names

Calibration make_calibration(const SynthConfig& config) {
  Calibration calibration;
  calibration.camera = CameraModel::rellis().scaled_to(config.image_width, config.image_height);
  calibration.has_camera_info = true;
  calibration.has_image_size = true;
  calibration.camera_to_lidar = config.camera_to_lidar;
  calibration.has_camera_transform = true;
  calibration.velodyne_to_lidar = Eigen::Isometry3d(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()));
  calibration.velodyne_to_lidar.translation() = Eigen::Vector3d(0.0, 0.0, -0.15);
  calibration.has_velodyne_transform = true;
  return calibration;
}

std::string describe(const SynthConfig& c, const SynthReport& r) {
  std::ostringstream out;
  out << "# Settings wildocc synth used for this sequence.\n"
      << "seed: " << c.seed << "\nscans: " << c.scans << "\ntrail_length_m: " << r.trail_length
      << "\nobjects: " << r.objects << "\nspeed_mps: " << c.trajectory.speed << "\nrate_hz: " << c.trajectory.rate_hz
      << "\nlidar:\n  beams: " << c.lidar.beams << "\n  columns: " << c.lidar.columns
      << "\n  fov_deg: [" << c.lidar.fov_down_deg << ", " << c.lidar.fov_up_deg << "]\n  max_range_m: " << c.lidar.max_range
      << "\n  range_noise_m: " << c.lidar.range_noise << "\n  dropout: " << c.lidar.dropout
      << "\n  boundary_label_noise: " << c.lidar.boundary_noise << "\n  boundary_width_m: " << c.lidar.boundary_width
      << "\n  random_label_noise: " << c.lidar.random_noise << "\n  void_share: " << c.lidar.void_share << "\ncamera:\n  width: " << c.image_width
      << "\n  height: " << c.image_height << "\n  every: " << c.image_every << "\nwindow: " << c.window << "\n";
  if (c.scene.close_pairs_per_100m > 0) out << "close_pairs_per_100m: " << c.scene.close_pairs_per_100m << "\n";
  return out.str();
}

}  // namespace

SynthConfig SynthConfig::preset(const std::string& size) {
  SynthConfig c;
  if (size == "plot") c.scans = 20;
  else if (size == "small") c.scans = 200;
  else if (size == "trail") c.scans = 2000;
  else throw Error("unknown size '" + size + "' (plot, small, trail)");
  return c;
}

fs::path truth_path(const fs::path& sequence, uint32_t frame) {
  return sequence / kTruthDir / (layout::frame_name(frame) + ".npz");
}

SynthReport synthesize(const fs::path& root, const SynthConfig& config, const Ontology& ontology, Progress& progress) {
  if (config.scans <= 0) throw Error("synth: --scans must be positive");
  if (config.window <= 0) throw Error("synth: --window must be positive");
  const auto start = std::chrono::steady_clock::now();
  SceneConfig scene_config = config.scene;
  scene_config.seed = config.seed;
  scene_config.trail_length = trail_length_for(config.scans, config.trajectory);
  const Scene scene = Scene::generate(scene_config);
  const Poses poses = make_trajectory(scene, config.scans, config.trajectory);
  const Calibration calibration = make_calibration(config);

  SynthReport report;
  report.scans = config.scans;
  report.objects = scene.objects().size();
  report.trail_length = scene_config.trail_length;
  report.sequence = root / config.sequence_name;
  const SequenceWriter writer(report.sequence, config.layout);
  writer.write_poses(poses);
  writer.write_calibration(calibration);
  if (config.write_truth) record_labels_folder(report.sequence / kTruthDir, OccupancyFormat::Occ3D, config.grid);

  const PixelRays rays(calibration.camera);
  // mask_camera's rays: every pixel of the image (camera_masks.h).
  const CameraMasker camera_masker(config.grid, calibration, 1);
  const Eigen::Isometry3d lidar_from_camera = calibration.camera_to_lidar;
  std::vector<uint32_t> frames;
  progress.begin("synth " + config.sequence_name, static_cast<size_t>(config.scans) * (config.write_truth ? 2 : 1));
  size_t done = 0;
  for (int w0 = 0; w0 < config.scans; w0 += config.window) {
    const int w1 = std::min(config.scans, w0 + config.window);
    ObservedCells observed;
    // The window's rays for mask_lidar: each return's beam from the sensor to
    // its true hit (before the range noise), less the self box as generate
    // drops it (the default self_box, tested on the return as written).
    std::vector<LidarRay> lidar_rays;
    GtConfig self_box;
    self_box.grid = config.grid;
    for (int i = w0; i < w1; ++i) {
      progress.check_cancelled();
      const auto frame = static_cast<uint32_t>(i);
      frames.push_back(frame);
      const Eigen::Isometry3d& pose = poses[static_cast<size_t>(i)];
      SimulatedScan scan = simulate_lidar(scene, pose, config.lidar, config.seed, frame);
      writer.write_scan(frame, scan.records, scan.labels);
      report.returns += scan.world_points.size();
      observed.add(scan.world_points);
      if (config.write_truth) {
        const Eigen::Vector3f origin = pose.translation().cast<float>();
        for (size_t p = 0; p < scan.true_world_points.size(); ++p) {
          const LidarPoint& r = scan.records[scan.record_of_point[p]];
          if (!in_self_box(Eigen::Vector3f(r.x, r.y, r.z), self_box)) lidar_rays.push_back({origin, scan.true_world_points[p]});
        }
      }
      if (config.image_every > 0 && i % config.image_every == 0) {
        const RenderedImage image = render_camera(scene, pose * lidar_from_camera, rays);
        writer.write_image_jpeg(frame, kFirstStamp + i / config.trajectory.rate_hz, encode_jpeg(image, config.jpeg_quality));
        ++report.images;
      }
      progress.advance(++done);
    }
    if (!config.write_truth) continue;
    observed.finish();
    for (int i = w0; i < w1; ++i) {
      progress.check_cancelled();
      const Eigen::Isometry3d& pose = poses[static_cast<size_t>(i)];
      OccupancyGrid truth = compute_truth(scene, pose, config.grid, ontology);
      add_hits_mask(truth, observed, pose, config.grid);
      add_lidar_mask(truth, lidar_rays, pose, config.grid);
      add_camera_mask(truth, camera_masker);
      write_occupancy(truth_path(report.sequence, static_cast<uint32_t>(i)), truth, OccupancyFormat::Occ3D, config.grid,
                      ontology);
      progress.advance(++done);
    }
  }
  progress.end();
  if (!config.layout.release) write_splits(root, config.sequence_name, frames);
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  write_file_atomically(report.sequence / "synth.yaml", describe(config, report));
  return report;
}

std::vector<SynthReport> synthesize_release(const fs::path& out, const SynthConfig& config, int sequences,
                                            const Ontology& ontology, Progress& progress) {
  if (sequences <= 0) throw Error("synth: --sequences must be positive");
  const fs::path root = out / kReleaseRoot;
  std::vector<SynthReport> reports;
  std::vector<std::pair<std::string, std::vector<uint32_t>>> splits;
  for (int n = 0; n < sequences; ++n) {
    SynthConfig c = config;
    char name[16];
    std::snprintf(name, sizeof name, "%05d", n);
    c.sequence_name = name;
    c.seed = config.seed + static_cast<uint64_t>(n);
    // Each sequence of the release has its own calibration: turn the mount by
    // n × 0.6° of yaw and move it 3 cm to the side per sequence.
    c.camera_to_lidar = Eigen::Isometry3d(Eigen::AngleAxisd(0.6 * n * M_PI / 180.0, Eigen::Vector3d::UnitZ())) *
                        config.camera_to_lidar;
    c.camera_to_lidar.translation() += Eigen::Vector3d(0.0, 0.03 * n, 0.0);
    c.layout.release = true;
    c.layout.extrinsics_folder = out / kReleaseCalibrationRoot / name;
    reports.push_back(synthesize(root, c, ontology, progress));
    std::vector<uint32_t> frames(static_cast<size_t>(c.scans));
    for (size_t i = 0; i < frames.size(); ++i) frames[i] = static_cast<uint32_t>(i);
    splits.emplace_back(name, std::move(frames));
  }
  write_splits(root, splits, false);
  return reports;
}

}  // namespace wildocc::synth
