// What real data brings and the synthetic world never does (issue 35, item
// 6): SemanticKITTI's .invalid voxels read as ignore (and `--mask invalid`,
// which would score only them, is refused); a pose or a sensor mount that is
// not a rotation is refused where it is read; the self box is tested in the
// ego frame SPEC names, not the sensor's.
#include <QtTest/QtTest>

#include <filesystem>

#include "core/common/progress.h"
#include "core/formats/occupancy_io.h"
#include "core/metrics/evaluate.h"
#include "core/ontology/ontology.h"
#include "core/pipeline/aggregate.h"
#include "core/pipeline/gt_config.h"
#include "core/rellis/poses.h"
#include "core/rellis/sequence.h"
#include "tests/support/test_support.h"

using namespace wildocc;
namespace fs = std::filesystem;

namespace {
GridSpec small() { return GridSpec::from_range({0, -2, -1, 4, 2, 1}, 0.2); }  // 20×20×10
}  // namespace

class TestRealDataChecks : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;
  fs::path dir() const { return fs::path(tmp_.path().toStdString()); }

 private slots:
  void semantickitti_invalid_voxels_read_as_ignore() {
    OccupancyGrid g(small().dims);
    for (size_t v = 0; v < g.size(); ++v) g.labels()[v] = static_cast<uint8_t>(1 + v % 3);
    std::vector<uint8_t> invalid(g.size(), 0);
    invalid[5] = invalid[77] = 1;
    g.set_mask("invalid", invalid);
    write_occupancy(dir() / "k" / "000000.label", g, OccupancyFormat::SemanticKitti, small(), Ontology::default_ontology());
    const OccupancyGrid read =
        read_occupancy(dir() / "k" / "000000.label", OccupancyFormat::SemanticKitti, small(), Ontology::default_ontology());
    QCOMPARE(read.labels()[5], uint8_t(kIgnore));
    QCOMPARE(read.labels()[77], uint8_t(kIgnore));
    QCOMPARE(read.labels()[6], g.labels()[6]);
    EvalOptions o;
    o.mask = "invalid";
    o.grid = small();
    SilentProgress quiet;
    bool refused = false;
    try {
      evaluate_folders(dir() / "k", dir() / "k", o, Ontology::default_ontology(), quiet);
    } catch (const Error& e) {
      refused = std::string(e.what()).find("--mask invalid") != std::string::npos;
    }
    QVERIFY(refused);
  }

  void a_pose_that_is_not_a_rotation_is_refused() {
    const fs::path file = dir() / "poses.txt";
    test::write_bytes(file, "1 0 0 0 0 1 0 0 0 0 1 0\n1.1 0 0 0 0 1 0 0 0 0 1 0\n");  // line 2 scales x
    WILDOCC_EXPECT_DATA_ERROR(read_poses(file), "line 2: the pose's rotation is not a rotation");
    test::write_bytes(file, "-1 0 0 0 0 1 0 0 0 0 1 0\n");  // a mirror
    WILDOCC_EXPECT_DATA_ERROR(read_poses(file), "det = -1");
    test::write_bytes(file, "-9.560401065e-01 2.931447042e-01 -7.314173326e-03 1.991954409e+00 -2.931821012e-01 "
                            "-9.560451289e-01 4.686893269e-03 -9.379883678e-01 -5.618741839e-03 6.625242644e-03 "
                            "9.999622672e-01 8.193719728e-01\n");  // a real RELLIS-3D pose
    QCOMPARE(read_poses(file).size(), size_t(1));
  }

  void a_sensor_mount_that_is_not_a_rotation_is_refused() {
    const fs::path file = dir() / "grid.yaml";
    test::write_bytes(file, "grid:\n  range: [0, -10, -2, 20, 10, 6]\n  voxel_size: 0.2\n"
                            "  sensor_to_ego: [2, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0]\n");
    WILDOCC_EXPECT_DATA_ERROR(GridSpec::from_yaml_file(file), "'sensor_to_ego' rotation is not a rotation");
  }

  // A mount 10 m behind the ego origin: returns 2–3 m ahead of the sensor
  // are 12–13 m ahead of the robot, not the robot itself.
  void the_self_box_is_in_the_ego_frame() {
    const fs::path root = dir() / "seq";
    test::write_small_sequence(root, 1);
    const Sequence seq = Sequence::open(root);
    GtConfig c = GtConfig::paper_depths();
    c.grid.sensor_to_ego = Eigen::Isometry3d::Identity();
    c.grid.sensor_to_ego.translation() = Eigen::Vector3d(10, 0, 0);
    SilentProgress quiet;
    const AggregatedCloud cloud = aggregate_window(seq, 0, 1, c, quiet);
    size_t near_sensor = 0;
    for (const auto& p : cloud.points) near_sensor += p.x() >= 1.5f && p.x() <= 3.5f;
    QCOMPARE(near_sensor, size_t(2));  // the records at x = 2 and 3 m
    c.grid.sensor_to_ego.translation() = Eigen::Vector3d::Zero();
    c.grid.min.x() = -10;  // the grid still holds them; now they are the robot
    const AggregatedCloud self = aggregate_window(seq, 0, 1, c, quiet);
    size_t kept = 0;
    for (const auto& p : self.points) kept += p.x() >= 1.5f && p.x() <= 3.5f;
    QCOMPARE(kept, size_t(0));
  }
};

QTEST_GUILESS_MAIN(TestRealDataChecks)
#include "test_real_data_checks.moc"
