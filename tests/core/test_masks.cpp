// Visibility masks (issue 36): mask_lidar, the voxels some LiDAR ray of the
// window passed through or ended in — exact in one grid (exact_lidar_mask),
// carried over from a world-aligned grid of finer cells (WorldVisibility), and
// written by generate beside each scan's labels (NNNNNN_masks.npz).
#include <algorithm>
#include <QtTest/QtTest>
#include <tbb/global_control.h>

#include <chrono>
#include <thread>

#include <cmath>
#include <random>

#include "core/common/atomic_file.h"
#include "core/common/progress.h"
#include "core/formats/npz.h"
#include "core/formats/occupancy_convert.h"
#include "core/formats/occupancy_io.h"
#include "core/metrics/evaluate.h"
#include "core/grid/ray_visibility.h"
#include "core/ontology/ontology.h"
#include "core/pipeline/camera_masks.h"
#include "core/pipeline/generate.h"
#include "core/pipeline/lidar_masks.h"
#include "core/pipeline/scan_record.h"
#include "core/rellis/layout.h"
#include "core/rellis/sequence.h"
#include "core/rellis/sequence_writer.h"
#include "tests/support/test_support.h"

using namespace wildocc;
namespace fs = std::filesystem;

namespace {
// 6 × 4 × 2 m ahead of the sensor, 0.2 m voxels (30 × 20 × 10), the default
// sensor_to_ego (a 180° yaw: ego (x, y, z) is os1 (−x, −y, z)).
GridSpec wall_grid() { return GridSpec::from_range({0, -2, -1, 6, 2, 1}, 0.2); }

// The wall: returns on the plane ego x = 4.1 over |y| ≤ 1.5, |z| ≤ 0.8, 1 cm apart.
constexpr double kWallX = 4.1, kWallY = 1.5, kWallZ = 0.8;

std::vector<LidarPoint> wall_records() {
  std::vector<LidarPoint> records;
  for (int a = 0; a <= 300; ++a)
    for (int b = 0; b <= 160; ++b) {
      const double y = -kWallY + 0.01 * a, z = -kWallZ + 0.01 * b;
      records.push_back({static_cast<float>(-kWallX), static_cast<float>(-y), static_cast<float>(z), 0.01f});
    }
  return records;
}

// Where a voxel lies against the rays from the ego origin to the wall, by its
// corners and with a margin: wholly inside the cone before the wall, wholly
// outside it (or behind the wall), or neither (its visibility depends on
// where exactly the rays fall; not checked).
enum class Side { Inside, Outside, Edge };
Side side_of(const GridSpec& g, int i, int j, int k) {
  constexpr double margin = 0.03;
  bool all_in = true;
  bool out_y_low = true, out_y_high = true, out_z_low = true, out_z_high = true, behind = true;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d p = g.min + g.voxel_size * Eigen::Vector3d(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1));
    const double y_reach = kWallY * p.x() / kWallX, z_reach = kWallZ * p.x() / kWallX;
    all_in = all_in && p.x() > margin && p.x() < kWallX - 0.1 - margin && std::abs(p.y()) < y_reach - margin &&
             std::abs(p.z()) < z_reach - margin;
    out_y_low = out_y_low && p.y() < -y_reach - margin;
    out_y_high = out_y_high && p.y() > y_reach + margin;
    out_z_low = out_z_low && p.z() < -z_reach - margin;
    out_z_high = out_z_high && p.z() > z_reach + margin;
    behind = behind && p.x() > kWallX + margin;
  }
  if (all_in) return Side::Inside;
  if (out_y_low || out_y_high || out_z_low || out_z_high || behind) return Side::Outside;
  return Side::Edge;
}

// A camera at the ego origin looking along ego +x (optical z), image x to
// ego −y, image y to ego −z: `width` × `height` pixels, focal `f`, no
// distortion, the principal point at the image centre.
Calibration forward_camera(const GridSpec& g, int width, int height, double f) {
  Calibration c;
  c.camera.width = width, c.camera.height = height;
  c.camera.fx = c.camera.fy = f;
  c.camera.cx = 0.5 * (width - 1), c.camera.cy = 0.5 * (height - 1);
  c.camera.distortion.fill(0.0);
  Eigen::Matrix3d ego_from_optical;
  ego_from_optical.col(0) = -Eigen::Vector3d::UnitY();
  ego_from_optical.col(1) = -Eigen::Vector3d::UnitZ();
  ego_from_optical.col(2) = Eigen::Vector3d::UnitX();
  Eigen::Isometry3d ego_from_camera = Eigen::Isometry3d::Identity();
  ego_from_camera.linear() = ego_from_optical;
  c.camera_to_lidar = g.sensor_to_ego.inverse() * ego_from_camera;
  c.has_camera_info = c.has_camera_transform = true;
  return c;
}

size_t count(const std::vector<uint8_t>& m) {
  size_t n = 0;
  for (uint8_t v : m) n += v != 0;
  return n;
}
}  // namespace

class TestMasks : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;
  SilentProgress quiet_;
  fs::path path(const std::string& name) { return fs::path(tmp_.path().toStdString()) / name; }
  const Ontology& ontology() { return Ontology::default_ontology(); }

  // The cheap pipeline of the other tests: what is written matters, not how good it is.
  static GtConfig cheap_config() {
    GtConfig c = GtConfig::paper_depths();
    c.depth_ground = 6;
    c.depth_non_ground = 6;
    c.depth_single = 6;
    return c;
  }

 private slots:
  // A ray along a voxel edge (y = 0 and z = 0 are voxel boundaries) belongs
  // to the voxels on the upper side of both planes, as its points do; it
  // ends in the voxel holding its end.
  void an_exact_ray_along_a_voxel_edge_takes_the_voxels_above_it() {
    const GridSpec g = wall_grid();
    const std::vector<LidarRay> ray{{Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(4.1f, 0, 0)}};
    const std::vector<uint8_t> mask = exact_lidar_mask(ray, g, Eigen::Isometry3d::Identity());
    for (int i = 0; i < g.dims[0]; ++i) {
      QCOMPARE(int(mask[g.linear_index(i, 10, 5)]), i <= 20 ? 1 : 0);  // x = 4.1 lies in voxel 20
      QCOMPARE(int(mask[g.linear_index(i, 9, 5)]), 0);
      QCOMPARE(int(mask[g.linear_index(i, 10, 4)]), 0);
      QCOMPARE(int(mask[g.linear_index(i, 9, 4)]), 0);
    }
    QCOMPARE(count(mask), size_t(21));
    // Carried over from world cells, the same ray marks only voxels that touch
    // it, and along its whole length.
    WorldVisibility world(g, {Eigen::Isometry3d::Identity()}, kMaskCellPerVoxel * g.voxel_size);
    world.add(ray[0]);
    world.finish();
    const std::vector<uint8_t> carried = world.mask(g, Eigen::Isometry3d::Identity(), kMaskSamplesPerAxis);
    for (size_t v = 0; v < carried.size(); ++v) {
      const auto [i, j, k] = g.unravel(v);
      if (carried[v]) QVERIFY(i <= 20 && (j == 9 || j == 10) && (k == 4 || k == 5));
    }
    for (int i = 0; i <= 20; ++i)
      QVERIFY(carried[g.linear_index(i, 9, 4)] || carried[g.linear_index(i, 10, 4)] || carried[g.linear_index(i, 9, 5)] ||
              carried[g.linear_index(i, 10, 5)]);
  }

  // When the world's cells are the grid's own voxels (an aligned grid, cells
  // of one voxel, the centre sampled), the carry-over is exact traversal:
  // the two-level traversal and its skipping of full blocks lose no cell.
  void on_an_aligned_grid_the_world_traversal_is_the_exact_one() {
    const GridSpec g = wall_grid();
    std::mt19937 rng(7);
    std::normal_distribution<double> direction;
    std::uniform_real_distribution<double> length(0.05, 2.5);
    std::vector<LidarRay> rays;
    // From three origins, up to 2.5 m in every direction: dense near each
    // (blocks fill and are skipped), sparse at their reach, none beyond.
    for (const Eigen::Vector3d o : {Eigen::Vector3d(0.3, 0.1, 0.05), Eigen::Vector3d(2.05, -1.3, 0.4), Eigen::Vector3d(5.5, 1.7, -0.9)})
      for (int n = 0; n < 20000; ++n) {
        const Eigen::Vector3d d = Eigen::Vector3d(direction(rng), direction(rng), direction(rng)).normalized();
        rays.push_back({o.cast<float>(), (o + length(rng) * d).cast<float>()});
      }
    WorldVisibility world(g, {Eigen::Isometry3d::Identity()}, g.voxel_size);
    for (const LidarRay& r : rays) world.add(r);
    world.finish();
    const std::vector<uint8_t> exact = exact_lidar_mask(rays, g, Eigen::Isometry3d::Identity());
    const std::vector<uint8_t> carried = world.mask(g, Eigen::Isometry3d::Identity(), 1);
    qInfo("%zu of %zu voxels observed", count(exact), exact.size());
    QVERIFY(count(exact) > 1000 && count(exact) < 5000);
    size_t differ = 0;
    for (size_t v = 0; v < exact.size(); ++v) differ += exact[v] != carried[v];
    QCOMPARE(differ, size_t(0));
  }

  // The same where the walk steps along two or three axes at once: rays
  // along voxel edges and faces, through voxel corners, up and down, starting
  // and ending on boundaries (voxels of 0.25 m: every coordinate exact),
  // against the voxels each ray holds a piece of positive length in (or
  // starts or ends in), found from the boundaries it crosses.
  void on_an_aligned_grid_rays_through_edges_and_corners_take_their_voxels() {
    const GridSpec g = GridSpec::from_range({0, -2, -1, 6, 2, 1}, 0.25);
    std::vector<LidarRay> rays;
    for (const float s : {1.0f, -1.0f})
      for (int n = 0; n < 16; ++n) {
        const Eigen::Vector3f o(0.25f * n + 1.0f, -1.0f + 0.125f * n, 0.25f * (n % 3) - 0.25f);
        for (const Eigen::Vector3f d : {Eigen::Vector3f(2.5f, 0, 0), Eigen::Vector3f(1.5f, 1.5f, 0), Eigen::Vector3f(0, 0.75f, 0.75f),
                                        Eigen::Vector3f(1.0f, -1.0f, 0.5f), Eigen::Vector3f(0.75f, 0.75f, 0.75f), Eigen::Vector3f(0, 0, 0)})
          rays.push_back({o, o + s * d});
      }
    std::vector<uint8_t> expected(g.voxel_count(), 0);
    for (const LidarRay& r : rays) {
      const Eigen::Vector3d a = (r.from.cast<double>() - g.min) / g.voxel_size, b = (r.to.cast<double>() - g.min) / g.voxel_size;
      std::vector<double> cuts{0, 1};
      for (int x = 0; x < 3; ++x)
        if (a[x] != b[x])
          for (int plane = 0; plane <= g.dims[x]; ++plane) {
            const double t = (plane - a[x]) / (b[x] - a[x]);
            if (t > 0 && t < 1) cuts.push_back(t);
          }
      std::sort(cuts.begin(), cuts.end());
      const auto take = [&](const Eigen::Vector3d& p) {
        const Eigen::Vector3d f = p.array().floor();
        if ((f.array() >= 0).all() && (f.array() < Eigen::Array3d(g.dims[0], g.dims[1], g.dims[2])).all())
          expected[g.linear_index(int(f.x()), int(f.y()), int(f.z()))] = 1;
      };
      take(a), take(b);
      for (size_t n = 1; n < cuts.size(); ++n)
        if (cuts[n] - cuts[n - 1] > 1e-9) take(a + 0.5 * (cuts[n - 1] + cuts[n]) * (b - a));
    }
    WorldVisibility world(g, {Eigen::Isometry3d::Identity()}, g.voxel_size);
    for (const LidarRay& r : rays) world.add(r);
    world.finish();
    const std::vector<uint8_t> carried = world.mask(g, Eigen::Isometry3d::Identity(), 1);
    QVERIFY(count(expected) > 300);
    size_t differ = 0;
    for (size_t v = 0; v < expected.size(); ++v) differ += expected[v] != carried[v];
    QCOMPARE(differ, size_t(0));
  }

  // A tilted grid (yaw, pitch, roll, an offset off the cells): the carry-over
  // keeps close to exact traversal in that grid.
  void on_a_tilted_grid_the_carry_over_stays_close_to_exact() {
    const GridSpec g = wall_grid();
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = (Eigen::AngleAxisd(0.37, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitY()) *
                     Eigen::AngleAxisd(-0.03, Eigen::Vector3d::UnitX())).toRotationMatrix();
    pose.translation() = Eigen::Vector3d(10.013, -3.471, 0.229);
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> x(0, 6), y(-2, 2), z(-1, 1);
    std::vector<LidarRay> rays;
    const Eigen::Vector3d origin = pose * Eigen::Vector3d(0.2, 0.05, 0.3);
    for (int n = 0; n < 30000; ++n) rays.push_back({origin.cast<float>(), (pose * Eigen::Vector3d(x(rng), y(rng), z(rng))).cast<float>()});
    WorldVisibility world(g, {pose}, kMaskCellPerVoxel * g.voxel_size);
    for (const LidarRay& r : rays) world.add(r);
    world.finish();
    const double iou = mask_iou(exact_lidar_mask(rays, g, pose), world.mask(g, pose, kMaskSamplesPerAxis));
    qInfo("carry-over against exact: IoU %.4f", iou);
    QVERIFY(iou > 0.995);
  }

  // The scene: returns on a wall, a post behind it. Voxels wholly in
  // the cone from the sensor to the wall are observed, the wall's own voxels
  // too; the post, everything behind the wall and beside the cone are not —
  // in the exact traversal and in what generate's carry-over writes.
  void a_post_behind_a_wall_is_unobserved_and_the_space_before_it_observed() {
    const fs::path root = path("wall");
    SequenceWriter writer(root);
    const std::vector<LidarPoint> records = wall_records();
    writer.write_scan(0, records, std::vector<uint16_t>(records.size(), 3));
    writer.write_poses({Eigen::Isometry3d::Identity()});
    const Sequence seq = Sequence::open(root);
    GtConfig c;
    c.grid = wall_grid();
    const std::vector<LidarRay> rays = window_rays(seq, 0, 1, c);
    QCOMPARE(rays.size(), records.size());  // none in the self box (3 m): the wall is 4.1 m away
    const Eigen::Isometry3d pose = world_from_ego(seq, 0, c.grid);
    const std::vector<uint8_t> exact = exact_lidar_mask(rays, c.grid, pose);
    const std::vector<uint8_t> carried = window_visibility(seq, 0, 1, {0}, c, quiet_)->mask(c.grid, pose, kMaskSamplesPerAxis);
    const GridSpec& g = c.grid;
    for (const auto* mask : {&exact, &carried}) {
      const char* which = mask == &exact ? "exact" : "carried";
      size_t inside = 0, outside = 0;
      for (int i = 0; i < g.dims[0]; ++i)
        for (int j = 0; j < g.dims[1]; ++j)
          for (int k = 0; k < g.dims[2]; ++k) {
            const int m = (*mask)[g.linear_index(i, j, k)];
            const Side s = side_of(g, i, j, k);
            const QString where = QString("%1: (%2, %3, %4)").arg(which).arg(i).arg(j).arg(k);
            if (s == Side::Inside) {
              QVERIFY2(m == 1, qPrintable(where + " in the cone"));
              ++inside;
            } else if (s == Side::Outside) {
              QVERIFY2(m == 0, qPrintable(where + " outside"));
              ++outside;
            }
          }
      qInfo("%s: %zu voxels wholly in the cone, %zu wholly outside", which, inside, outside);
      QVERIFY(inside > 300 && outside > 2000);
      // The wall: the voxels holding its returns (x in [4.0, 4.2)), away from its rim.
      for (int j = 4; j < 16; ++j)
        for (int k = 2; k < 8; ++k) QVERIFY2((*mask)[g.linear_index(20, j, k)] == 1, which);
      // The post, 1 m behind the wall: a column of 0.4 × 0.4 m, floor to ceiling.
      for (int i = 25; i < 27; ++i)
        for (int j = 9; j < 11; ++j)
          for (int k = 0; k < g.dims[2]; ++k) QVERIFY2((*mask)[g.linear_index(i, j, k)] == 0, which);
    }
    const double iou = mask_iou(exact, carried);
    qInfo("carried against exact on the wall: IoU %.4f", iou);
    QVERIFY(iou > 0.98);
  }

  // The synthetic truth's mask_lidar is the definition evaluated exactly: every
  // point of every ray of the window short of its return (its beam to the true
  // hit, range noise 2 cm) lies in an observed voxel of every scan's grid; the
  // old mask, the voxels holding a return, is mask_lidar_hits; generate's
  // carry-over comes close to the truth.
  void the_synthetic_truths_mask_lidar_holds_every_ray_of_the_window() {
    const fs::path seq_root = test::synthesize_plot(path("truth-world"), 3);
    const Sequence seq = Sequence::open(seq_root);
    GtConfig c = cheap_config();
    const GridSpec& g = c.grid;
    std::vector<std::vector<uint8_t>> truth(seq.size()), hits(seq.size());
    for (size_t i = 0; i < seq.size(); ++i) {
      const auto arrays = read_npz(seq_root / "wildocc_truth" / (layout::frame_name(seq.frame(i)) + ".npz"));
      const NpyArray& m = arrays.at("mask_lidar");
      truth[i].assign(m.data.begin(), m.data.end());
      const NpyArray& h = arrays.at("mask_lidar_hits");
      hits[i].assign(h.data.begin(), h.data.end());
      QCOMPARE(truth[i].size(), g.voxel_count());
      QVERIFY(count(truth[i]) > 5 * count(hits[i]));  // free space seen, not only surfaces
    }
    size_t checked = 0;
    for (size_t j = 0; j < seq.size(); ++j) {
      const Scan scan = read_scan(seq.scan_path(j), std::nullopt);
      const Eigen::Isometry3d& world_from_sensor = seq.poses()[j];
      for (size_t p = 0; p < scan.points.size(); p += 7) {
        const Eigen::Vector3f q(scan.points[p].x, scan.points[p].y, scan.points[p].z);
        if (in_self_box(q, c)) continue;
        const double range = q.cast<double>().norm();
        for (double f : {0.2, 0.5, 0.8}) {
          if (f * range > range - 0.1) continue;
          const Eigen::Vector3d w = world_from_sensor * (f * q.cast<double>());
          for (size_t i = 0; i < seq.size(); ++i) {
            const auto v = g.voxel_of(world_from_ego(seq, i, g).inverse() * w);
            if (!v) continue;
            QVERIFY2(truth[i][g.linear_index((*v)[0], (*v)[1], (*v)[2])] == 1, qPrintable(QString("scan %1's ray in grid %2").arg(j).arg(i)));
            ++checked;
          }
        }
      }
    }
    QVERIFY(checked > 10000);
    const auto visibility = window_visibility(seq, 0, seq.size(), {0, 1, 2}, c, quiet_);
    for (size_t i = 0; i < seq.size(); ++i) {
      const double iou = mask_iou(truth[i], visibility->mask(g, world_from_ego(seq, i, g), kMaskSamplesPerAxis));
      qInfo("scan %zu: generate's mask_lidar against the truth's: IoU %.4f", i, iou);
      QVERIFY(iou > 0.9);
    }
  }

  // The traversal begun ahead on its idle-class thread (VisibilityAhead, what
  // generate runs beside the Poisson solves) gives every grid the mask the
  // plain traversal gives, however many scans the thread took.
  void the_traversal_begun_ahead_gives_the_same_masks() {
    const fs::path seq_root = test::synthesize_plot(path("ahead-world"), 3);
    const Sequence seq = Sequence::open(seq_root);
    const GtConfig c = cheap_config();
    const auto plain = window_visibility(seq, 0, seq.size(), {0, 1, 2}, c, quiet_);
    const tbb::global_control two(tbb::global_control::max_allowed_parallelism, 2);
    VisibilityAhead ahead(seq, 0, seq.size(), {0, 1, 2}, c, quiet_, /*start_thread=*/true);
    while (ahead.scans_done() < 1) std::this_thread::sleep_for(std::chrono::milliseconds(5));  // this core idle: the thread runs
    const auto early = ahead.finish();
    QVERIFY(ahead.scans_done_ahead() >= 1);
    for (size_t i = 0; i < seq.size(); ++i) {
      const Eigen::Isometry3d pose = world_from_ego(seq, i, c.grid);
      QVERIFY2(early->mask(c.grid, pose, kMaskSamplesPerAxis) == plain->mask(c.grid, pose, kMaskSamplesPerAxis),
               qPrintable(QString("grid %1").arg(i)));
    }
  }

  // finish() as soon as one scan is done stops the threads inside the scans
  // they hold: those are traversed again in full, and the masks are the same.
  void a_traversal_stopped_within_its_scans_gives_the_same_masks() {
    const fs::path seq_root = test::synthesize_plot(path("stopped-world"), 3);
    const Sequence seq = Sequence::open(seq_root);
    const GtConfig c = cheap_config();
    const auto plain = window_visibility(seq, 0, seq.size(), {0, 1, 2}, c, quiet_);
    const tbb::global_control two(tbb::global_control::max_allowed_parallelism, 2);
    size_t abandoned = 0;
    for (int attempt = 0; attempt < 5; ++attempt) {
      VisibilityAhead ahead(seq, 0, seq.size(), {0, 1, 2}, c, quiet_, /*start_thread=*/true);
      while (ahead.scans_done() < 1) std::this_thread::sleep_for(std::chrono::microseconds(200));  // this core idle: the threads run
      const auto stopped = ahead.finish();
      abandoned += ahead.scans_abandoned();
      QCOMPARE(ahead.scans_done(), seq.size());
      for (size_t i = 0; i < seq.size(); ++i) {
        const Eigen::Isometry3d pose = world_from_ego(seq, i, c.grid);
        QVERIFY2(stopped->mask(c.grid, pose, kMaskSamplesPerAxis) == plain->mask(c.grid, pose, kMaskSamplesPerAxis),
                 qPrintable(QString("attempt %1, grid %2").arg(attempt).arg(i)));
      }
    }
    qInfo("scans a thread left half traversed, over the attempts: %zu", abandoned);
  }

  // The camera on the scene: a wall of occupied voxels 4 m ahead
  // (i = 20), a post behind it (i = 25-26). Every voxel before the wall
  // whose centre is in view is seen, the wall's own voxels in view too (the
  // occluding voxel is visible); the post and all behind the wall are not,
  // nor anything out of view.
  void the_camera_sees_up_to_the_wall_and_not_the_post_behind_it() {
    const GridSpec g = wall_grid();
    std::vector<uint8_t> occupied(g.voxel_count(), 0);
    for (int j = 0; j < g.dims[1]; ++j)
      for (int k = 0; k < g.dims[2]; ++k) occupied[g.linear_index(20, j, k)] = 1;
    for (int i = 25; i < 27; ++i)
      for (int j = 9; j < 11; ++j)
        for (int k = 0; k < g.dims[2]; ++k) occupied[g.linear_index(i, j, k)] = 1;
    const Calibration calibration = forward_camera(g, 64, 40, 40.0);
    const CameraMasker camera(g, calibration, 1);
    QCOMPARE(camera.rays(), size_t(64 * 40));
    const std::vector<uint8_t> seen = camera.mask(occupied);
    const Eigen::Isometry3d camera_from_ego = calibration.lidar_to_camera() * g.sensor_to_ego.inverse();
    size_t in_view = 0, out_of_view = 0;
    for (int i = 0; i < g.dims[0]; ++i)
      for (int j = 0; j < g.dims[1]; ++j)
        for (int k = 0; k < g.dims[2]; ++k) {
          const int m = seen[g.linear_index(i, j, k)];
          const QString where = QString("(%1, %2, %3)").arg(i).arg(j).arg(k);
          if (i > 20) {
            QVERIFY2(m == 0, qPrintable(where + " behind the wall"));
            continue;
          }
          const Eigen::Vector3d p = camera_from_ego * g.center(i, j, k);
          const auto px = calibration.camera.project(p);
          // A margin of 2 pixels: a voxel at the edge of the view may be seen or not.
          const bool inside = p.z() > 0.3 && px && px->x() > 1.5 && px->y() > 1.5 && px->x() < 62 - 0.5 && px->y() < 38 - 0.5;
          // Out of view: all 8 corners behind the camera, or beyond one edge of the view.
          int behind = 0, left = 0, right = 0, above = 0, below = 0;
          for (int c = 0; c < 8; ++c) {
            const Eigen::Vector3d q = camera_from_ego * (g.min + g.voxel_size * Eigen::Vector3d(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1)));
            if (q.z() <= 0) {
              ++behind;
              continue;
            }
            const double u = 40.0 * q.x() / q.z() + 31.5, v = 40.0 * q.y() / q.z() + 19.5;
            left += u < -2.5, right += u > 65.5, above += v < -2.5, below += v > 41.5;
          }
          const bool outside = behind == 8 || left == 8 || right == 8 || above == 8 || below == 8;
          if (inside) {
            QVERIFY2(m == 1, qPrintable(where + " in view"));
            ++in_view;
          }
          if (outside) {
            QVERIFY2(m == 0, qPrintable(where + " out of view"));
            ++out_of_view;
          }
        }
    qInfo("%zu voxels in view, %zu out of view, %zu seen", in_view, out_of_view, count(seen));
    QVERIFY(in_view > 2000 && out_of_view > 500);
    // Pixel steps: fewer rays, never more voxels than every pixel sees.
    const CameraMasker sparse(g, calibration, 3);
    QCOMPARE(sparse.rays(), size_t(22 * 14));  // 0, 3, …, 63 and 0, 3, …, 39
    const std::vector<uint8_t> sparse_seen = sparse.mask(occupied);
    for (size_t v = 0; v < seen.size(); ++v)
      if (sparse_seen[v]) QVERIFY(seen[v]);
  }

  // One pixel, the principal point: its ray runs along the voxel edge
  // y = 0, z = 0 and takes the voxels above both planes, as a LiDAR ray does,
  // up to and including the wall's voxel.
  void a_camera_ray_along_a_voxel_edge_stops_at_the_first_occupied_voxel() {
    const GridSpec g = wall_grid();
    std::vector<uint8_t> occupied(g.voxel_count(), 0);
    for (int j = 0; j < g.dims[1]; ++j)
      for (int k = 0; k < g.dims[2]; ++k) occupied[g.linear_index(20, j, k)] = 1;
    const std::vector<uint8_t> seen = CameraMasker(g, forward_camera(g, 1, 1, 10.0), 1).mask(occupied);
    for (int i = 0; i < g.dims[0]; ++i) QCOMPARE(int(seen[g.linear_index(i, 10, 5)]), i <= 20 ? 1 : 0);
    QCOMPARE(count(seen), size_t(21));
  }

  // The synthetic truth's mask_camera: what every pixel sees of the truth's
  // occupancy. generate's, through its own labels at its pixel step, comes
  // close; a scan's masks come with its labels when read.
  void generate_writes_mask_camera_and_readers_take_it() {
    const fs::path seq_root = test::synthesize_plot(path("camera-world"), 3, 160, 100);
    const Sequence seq = Sequence::open(seq_root);
    const GtConfig c = cheap_config();
    const fs::path out = path("camera-generated");
    QCOMPARE(generate_ground_truth(seq, out, c, quiet_).scans_written, size_t(3));
    const int step = CameraMasker::pixel_step_for(c.grid, seq.calibration());
    qInfo("pixel step %d", step);
    for (size_t i = 0; i < seq.size(); ++i) {
      const std::string name = layout::frame_name(seq.frame(i));
      const OccupancyGrid truth = read_occupancy(seq_root / "wildocc_truth" / (name + ".npz"), OccupancyFormat::Occ3D, c.grid, ontology());
      const OccupancyGrid generated = read_occupancy(out / (name + ".npy"), OccupancyFormat::WildOcc, c.grid, ontology());
      QVERIFY(generated.mask(kMaskLidar) && generated.mask(kMaskCamera));
      const std::vector<uint8_t>& truth_camera = *truth.mask(kMaskCamera);
      // The truth's: exactly every pixel's walk through the truth's occupancy.
      std::vector<uint8_t> truth_occupied(truth.size());
      for (size_t v = 0; v < truth.size(); ++v) truth_occupied[v] = truth.labels()[v] != kEmpty;
      QVERIFY(truth_camera == CameraMasker(c.grid, seq.calibration(), 1).mask(truth_occupied));
      // generate's: its pixel step's walk through its own labels.
      std::vector<uint8_t> generated_occupied(generated.size());
      for (size_t v = 0; v < generated.size(); ++v) generated_occupied[v] = generated.labels()[v] != kEmpty;
      QVERIFY(*generated.mask(kMaskCamera) == CameraMasker(c.grid, seq.calibration(), step).mask(generated_occupied));
      const double iou = mask_iou(truth_camera, *generated.mask(kMaskCamera));
      qInfo("scan %zu: %zu voxels seen by the camera in the truth, IoU of generate's %.4f", i, count(truth_camera), iou);
      QVERIFY(count(truth_camera) > 5000);
      QVERIFY(iou > 0.8);  // depth-6 meshes of 3 scans: coarse labels, their occlusion a little off
    }
    // convert --to occ3d carries the masks, not all ones; eval scores inside
    // a generated folder's mask as inside the truth's.
    OccupancyConversion to_occ3d;
    to_occ3d.to = OccupancyFormat::Occ3D;
    const fs::path occ3d = path("camera-occ3d");
    QCOMPARE(convert_occupancy(out, occ3d, to_occ3d, ontology(), quiet_), size_t(3));
    size_t camera_voxels = 0;
    for (size_t i = 0; i < seq.size(); ++i) {
      const std::string name = layout::frame_name(seq.frame(i));
      const auto written = read_npz(masks_path(out, seq.frame(i)));
      const auto converted = read_npz(occ3d / (name + ".npz"));
      for (const char* mask : {kMaskLidar, kMaskCamera}) QVERIFY(converted.at(mask).data == written.at(mask).data);
      camera_voxels += count(std::vector<uint8_t>(written.at(kMaskCamera).data.begin(), written.at(kMaskCamera).data.end()));
    }
    EvalOptions inside_camera;
    inside_camera.mask = kMaskCamera;
    const DatasetEvalResult scored = evaluate_dataset(out, seq_root / "wildocc_truth", inside_camera, ontology(), quiet_);
    QCOMPARE(size_t(scored.overall.matrix.total()), camera_voxels);
  }

  // A sequence without camera calibration gets no mask_camera, and the
  // manifest says why.
  void without_a_camera_no_mask_camera_and_the_manifest_says_why() {
    const fs::path root = path("no-camera");
    SequenceWriter writer(root);
    const std::vector<LidarPoint> records = wall_records();
    writer.write_scan(0, records, std::vector<uint16_t>(records.size(), 3));
    writer.write_poses({Eigen::Isometry3d::Identity()});
    const Sequence seq = Sequence::open(root);
    QVERIFY(!seq.calibration().camera_ready());
    GtConfig c = cheap_config();
    c.grid = wall_grid();
    const fs::path out = path("no-camera-out");
    const GenerateReport report = generate_ground_truth(seq, out, c, quiet_);
    QCOMPARE(report.windows.at(0).masks.at(kMaskCamera).rfind("not written: no camera", 0), size_t(0));
    const auto arrays = read_npz(masks_path(out, 0));
    QVERIFY(arrays.count(kMaskLidar) && !arrays.count(kMaskCamera));
    const std::string manifest = read_file(out / "manifest.json");
    QVERIFY2(manifest.find("not written: no camera") != std::string::npos, manifest.c_str());
  }

  // generate writes NNNNNN_masks.npz (uint8 mask_lidar, the grid's shape) for
  // every scan, the carry-over of its window's rays; a scan whose masks file
  // is lost or another one is redone on resume; --no-masks writes none under
  // another config hash.
  void generate_writes_each_scans_masks_and_resumes_on_them() {
    const fs::path seq_root = test::synthesize_plot(path("world"), 4);
    const Sequence seq = Sequence::open(seq_root);
    const GtConfig c = cheap_config();
    const fs::path out = path("generated");
    QCOMPARE(generate_ground_truth(seq, out, c, quiet_).scans_written, size_t(4));
    const auto visibility = window_visibility(seq, 0, 4, {0, 1, 2, 3}, c, quiet_);
    const std::vector<LidarRay> rays = window_rays(seq, 0, 4, c);
    for (size_t i = 0; i < 4; ++i) {
      const auto arrays = read_npz(masks_path(out, seq.frame(i)));
      // mask_lidar only: a world without camera images has no image size, so no mask_camera.
      QCOMPARE(arrays.size(), size_t(1));
      const NpyArray& m = arrays.at(kMaskLidar);
      QCOMPARE(m.dtype, std::string("|u1"));
      QVERIFY(m.shape == (std::vector<size_t>{100, 100, 40}));
      const std::vector<uint8_t> written(m.data.begin(), m.data.end());
      const Eigen::Isometry3d pose = world_from_ego(seq, i, c.grid);
      QVERIFY(written == visibility->mask(c.grid, pose, kMaskSamplesPerAxis));
      const double iou = mask_iou(written, exact_lidar_mask(rays, c.grid, pose));
      qInfo("scan %zu: %zu voxels observed, IoU against exact %.4f", i, count(written), iou);
      QVERIFY(count(written) > 10000);
      QVERIFY(iou > 0.95);  // 1024 columns, 4 scans: sparser rays than a real window's
    }
    QVERIFY(read_file(out / "manifest.json").find("not written: no camera image") != std::string::npos);
    // Resumes: all done; a lost masks file and a changed one are redone, the rest kept.
    QCOMPARE(generate_ground_truth(seq, out, c, quiet_).scans_written, size_t(0));
    fs::remove(masks_path(out, seq.frame(1)));
    const std::string kept = read_file(masks_path(out, seq.frame(0)));
    write_npz(masks_path(out, seq.frame(2)), {{kMaskLidar, make_npy("|u1", {1}, std::vector<uint8_t>{1})}});
    const std::string hash = c.hash(ontology());
    QVERIFY(read_scan_record(out / "000001.npy", vote_side_path(out, 1), hash).state == ScanState::Missing);
    QVERIFY(read_scan_record(out / "000002.npy", vote_side_path(out, 2), hash).state == ScanState::Missing);
    QVERIFY(read_scan_record(out / "000003.npy", vote_side_path(out, 3), hash).state == ScanState::Done);
    QCOMPARE(generate_ground_truth(seq, out, c, quiet_).scans_written, size_t(2));
    QVERIFY(fs::exists(masks_path(out, seq.frame(1))));
    QCOMPARE(read_file(masks_path(out, seq.frame(0))), kept);
    // Without masks: none written, another hash, and the first run's scans are rewritten.
    GtConfig without = c;
    without.masks = false;
    QVERIFY(without.hash(ontology()) != hash);
    const fs::path bare = path("bare");
    QCOMPARE(generate_ground_truth(seq, bare, without, quiet_).scans_written, size_t(4));
    for (size_t i = 0; i < 4; ++i) QVERIFY(!fs::exists(masks_path(bare, seq.frame(i))));
    // Rewritten without masks, a scan keeps no masks file of the config before.
    QCOMPARE(generate_ground_truth(seq, out, without, quiet_).scans_written, size_t(4));
    for (size_t i = 0; i < 4; ++i) QVERIFY(!fs::exists(masks_path(out, seq.frame(i))));
  }
};

QTEST_GUILESS_MAIN(TestMasks)
#include "test_masks.moc"
