// The synthetic world: deterministic, readable as real RELLIS-3D data, LiDAR
// returns land in truth-occupied voxels, and the camera sees objects where
// the calibration projects them.
#include <QtTest/QtTest>

#include "core/common/progress.h"
#include "core/formats/occupancy_io.h"
#include "core/ontology/ontology.h"
#include "core/rellis/sequence.h"
#include "core/synth/camera_render.h"
#include "core/synth/synth_sequence.h"
#include "core/synth/truth.h"
#include "tests/support/test_support.h"

using namespace wildocc;
using namespace wildocc::synth;
namespace fs = std::filesystem;

namespace {
SynthConfig small_config(int scans) {
  SynthConfig c = SynthConfig::preset("plot");
  c.scans = scans;
  c.image_width = 240;
  c.image_height = 150;
  return c;
}
}  // namespace

class TestSynth : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;
  fs::path root_;
  SilentProgress quiet_;
  const Ontology& ontology() { return Ontology::default_ontology(); }

 private slots:
  void initTestCase() {
    root_ = fs::path(tmp_.path().toStdString()) / "a";
    synthesize(root_, small_config(6), ontology(), quiet_);
  }

  void writes_a_sequence_the_reader_reads_as_real_data() {
    const Sequence seq = Sequence::open(root_ / "00000");
    QCOMPARE(seq.size(), size_t(6));
    QVERIFY(seq.problems().empty());
    QCOMPARE(seq.image_count(), size_t(6));
    QVERIFY(seq.calibration().has_camera_transform);
    for (size_t i = 0; i < seq.size(); ++i) {
      const Scan scan = seq.load_scan(i);
      QCOMPARE(scan.record_count, 64u * 2048u);
      QVERIFY(scan.points.size() > scan.record_count / 4);  // real RELLIS: ~60 % returns
      QVERIFY(scan.points.size() < scan.record_count);      // dropouts are zero records
      for (const auto& p : scan.points) QVERIFY(std::abs(p.intensity) < 0.05f);
    }
    QVERIFY(fs::exists(root_ / "pt_train.lst") && fs::exists(truth_path(root_ / "00000", 5)));
    // Poses advance along the trail at about 2 m/s, 10 Hz.
    const double step = (seq.poses()[5].translation() - seq.poses()[0].translation()).norm() / 5;
    QVERIFY(std::abs(step - 0.2) < 0.02);
  }

  void is_deterministic_for_a_seed() {
    const fs::path other = fs::path(tmp_.path().toStdString()) / "b";
    synthesize(other, small_config(6), ontology(), quiet_);
    for (const char* file : {"os1_cloud_node_kitti_bin/000004.bin", "os1_cloud_node_semantickitti_label_id/000004.label",
                             "poses.txt"})
      QVERIFY2(test::read_bytes(root_ / "00000" / file) == test::read_bytes(other / "00000" / file), file);
    const GridSpec spec;
    QCOMPARE(read_occupancy(truth_path(root_ / "00000", 4), OccupancyFormat::Occ3D, spec, ontology()),
             read_occupancy(truth_path(other / "00000", 4), OccupancyFormat::Occ3D, spec, ontology()));
  }

  // Measured with the default noise: 99.9 % of the returns inside the grid
  // fall in a truth-occupied voxel or one of its 26 neighbours.
  void lidar_returns_fall_in_truth_occupied_voxels() {
    const Sequence seq = Sequence::open(root_ / "00000");
    const GridSpec spec;
    size_t inside = 0, near_occupied = 0, same_class = 0;
    for (size_t i = 0; i < seq.size(); ++i) {
      const Scan scan = seq.load_scan(i);
      const OccupancyGrid truth = read_occupancy(truth_path(seq.root(), seq.frame(i)), OccupancyFormat::Occ3D, spec, ontology());
      for (size_t p = 0; p < scan.points.size(); ++p) {
        const auto& q = scan.points[p];
        const auto v = spec.voxel_of(spec.sensor_to_ego * Eigen::Vector3d(q.x, q.y, q.z));
        if (!v) continue;
        ++inside;
        bool hit = false;
        for (int di = -1; di <= 1 && !hit; ++di)
          for (int dj = -1; dj <= 1 && !hit; ++dj)
            for (int dk = -1; dk <= 1 && !hit; ++dk) {
              const int i2 = (*v)[0] + di, j2 = (*v)[1] + dj, k2 = (*v)[2] + dk;
              if (!spec.contains(i2, j2, k2)) continue;
              const uint8_t t = truth.at(i2, j2, k2);
              if (t != kEmpty && t != kIgnore) hit = true;
            }
        near_occupied += hit;
        same_class += truth.at((*v)[0], (*v)[1], (*v)[2]) == ontology().to_occupancy(scan.labels[p]);
      }
    }
    QVERIFY(inside > 50000);
    const double rate = double(near_occupied) / inside, agreement = double(same_class) / inside;
    qInfo("returns in the grid: %zu; in or next to a truth-occupied voxel: %.4f; label = truth class of its voxel: %.4f",
          inside, rate, agreement);
    QVERIFY(rate > 0.995);
    QVERIFY(agreement > 0.75);
    // The hits mask covers every voxel holding a return.
    const OccupancyGrid truth = read_occupancy(truth_path(seq.root(), seq.frame(0)), OccupancyFormat::Occ3D, spec, ontology());
    QVERIFY(truth.mask("mask_lidar") && truth.mask("mask_lidar_hits") && truth.mask("mask_camera"));
    const Scan scan = seq.load_scan(0);
    for (const auto& q : scan.points)
      if (auto v = spec.voxel_of(spec.sensor_to_ego * Eigen::Vector3d(q.x, q.y, q.z)))
        QCOMPARE(int((*truth.mask("mask_lidar_hits"))[spec.linear_index((*v)[0], (*v)[1], (*v)[2])]), 1);
  }

  // --close-pairs: bushes 0.2-0.6 m from a barrier or a thin trunk (the
  // paper's Fig. 2 case); none asked for leaves the world as it was.
  void close_pairs_put_a_bush_within_a_hand_of_a_barrier_or_a_trunk() {
    SceneConfig sc;
    sc.seed = 3;
    sc.trail_length = 100;
    const Scene plain = Scene::generate(sc);
    QCOMPARE(Scene::generate(sc).objects().size(), plain.objects().size());
    sc.close_pairs_per_100m = 10;
    const Scene paired = Scene::generate(sc);
    const auto close_bushes = [](const Scene& scene) {
      int close = 0;
      for (const SceneObject& bush : scene.objects()) {
        if (bush.raw_class != raw::kBush) continue;
        for (const SceneObject& partner : scene.objects()) {
          const bool barrier = partner.raw_class == raw::kBarrier, trunk = partner.raw_class == raw::kTree && partner.shape == Shape::Cylinder;
          if (!barrier && !trunk) continue;
          const double gap = (bush.center - partner.center).head<2>().norm() - (barrier ? partner.half.y() : partner.half.x()) - bush.half.x();
          if (gap >= 0.2 - 1e-9 && gap <= 0.6 + 1e-9) {
            ++close;
            break;
          }
        }
      }
      return close;
    };
    const int before = close_bushes(plain), after = close_bushes(paired);
    qInfo("bushes 0.2-0.6 m from a barrier or a trunk: %d without close pairs, %d with 10 asked for", before, after);
    QVERIFY(after >= before + 7);
  }

  void camera_sees_objects_where_the_calibration_projects_them() {
    SceneConfig sc;
    sc.seed = 1;
    sc.trail_length = trail_length_for(6, {});
    const Scene scene = Scene::generate(sc);
    const Sequence seq = Sequence::open(root_ / "00000");
    const Calibration& cal = seq.calibration();
    const Eigen::Isometry3d world_from_camera = seq.poses()[0] * cal.camera_to_lidar;
    const RenderedImage image = render_camera(scene, world_from_camera, PixelRays(cal.camera));
    QCOMPARE(image.width, 240);
    int checked = 0, matched = 0;
    for (const auto& o : scene.objects()) {
      if (o.extinction > 0) continue;  // solid objects: their centre's projection is on them
      const Eigen::Vector3d c = world_from_camera.inverse() * o.center;
      if (c.z() < 2 || c.z() > 25) continue;
      const auto px = cal.camera.project(c);
      if (!px || px->x() < 2 || px->y() < 2 || px->x() >= image.width - 2 || px->y() >= image.height - 2) continue;
      const size_t at = static_cast<size_t>(std::lround(px->y())) * image.width + static_cast<size_t>(std::lround(px->x()));
      ++checked;
      matched += image.labels[at] == o.raw_class && image.depth[at] <= c.norm() + 0.05;
    }
    qInfo("solid objects 2-25 m ahead: %d; seen at their projected centre: %d", checked, matched);
    QVERIFY(checked >= 3);
    QVERIFY(matched >= checked * 7 / 10);
  }
};

QTEST_APPLESS_MAIN(TestSynth)
#include "test_synth.moc"
