// RELLIS-3D sequence reader and writer: round trips and every bad input of SPEC §1.
#include <QtTest/QtTest>
#include <cmath>
#include <limits>

#include "core/ontology/ontology.h"
#include "core/rellis/layout.h"
#include "core/rellis/sequence.h"
#include "core/rellis/sequence_writer.h"
#include "tests/support/test_support.h"

using namespace wildocc;
namespace fs = std::filesystem;

class TestRellisIo : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;
  fs::path seq_;
  int case_ = 0;

  fs::path fresh_sequence(int scans = 3) {
    seq_ = fs::path(tmp_.path().toStdString()) / ("seq" + std::to_string(case_++));
    test::write_small_sequence(seq_, scans);
    return seq_;
  }
  fs::path scan_file(int frame) { return seq_ / layout::kScansDir / (layout::frame_name(frame) + ".bin"); }
  fs::path label_file(int frame) { return seq_ / layout::kLabelsDir / (layout::frame_name(frame) + ".label"); }

 private slots:
  void opens_and_reads_a_written_sequence() {
    const auto root = fresh_sequence(4);
    const Sequence seq = Sequence::open(root);
    QCOMPARE(seq.size(), size_t(4));
    QVERIFY(seq.has_labels());
    QCOMPARE(seq.poses().size(), size_t(4));
    QCOMPARE(seq.poses()[2].translation().x(), 0.4);
    const Scan scan = seq.load_scan(1);
    QCOMPARE(scan.record_count, 96u);
    QCOMPARE(scan.points.size(), size_t(64));  // every third record is a zero record
    QCOMPARE(scan.labels.size(), scan.points.size());
    QCOMPARE(scan.record_index[0], 1u);
    QCOMPARE(scan.record_index[1], 2u);
    QCOMPARE(scan.record_index[2], 4u);
    QCOMPARE(scan.points[2].x, 5.0f);
    QCOMPARE(scan.labels[0], uint16_t(4));
    QCOMPARE(scan.labels[1], uint16_t(19));
  }

  void keeps_only_the_low_16_bits_of_labels() {
    fresh_sequence(1);
    std::string bytes = test::read_bytes(label_file(0));
    auto* words = reinterpret_cast<uint32_t*>(bytes.data());
    for (size_t i = 0; i < bytes.size() / 4; ++i) words[i] |= 0x00070000u;  // instance 7
    test::write_bytes(label_file(0), bytes);
    const Scan scan = Sequence::open(seq_).load_scan(0);
    QCOMPARE(scan.labels[0], uint16_t(4));
  }

  void matches_images_by_frame_number() {
    fresh_sequence(3);
    test::write_bytes(seq_ / layout::kImagesDir / "frame000002-1581624652_200.jpg", "jpeg");
    const Sequence seq = Sequence::open(seq_);
    QVERIFY(!seq.image_path(0));
    QVERIFY(seq.image_path(2));
    QCOMPARE(seq.image_path(2)->filename().string(), std::string("frame000002-1581624652_200.jpg"));
    QCOMPARE(seq.image_count(), size_t(1));
  }

  void round_trips_calibration() {
    fresh_sequence(1);
    Calibration c;
    c.camera = CameraModel::rellis().scaled_to(480, 300);
    c.camera_to_lidar = default_camera_to_lidar();
    c.velodyne_to_lidar = Eigen::Isometry3d(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()));
    SequenceWriter(seq_).write_calibration(c);
    const Calibration r = Sequence::open(seq_).calibration();
    QVERIFY(r.has_camera_info && r.has_camera_transform && r.has_velodyne_transform);
    QVERIFY(std::abs(r.camera.fx - c.camera.fx) < 1e-5);
    QVERIFY(std::abs(r.camera.distortion[0] - (-0.134313)) < 1e-9);
    QVERIFY((r.camera_to_lidar.matrix() - c.camera_to_lidar.matrix()).norm() < 1e-9);
    QCOMPARE(r.kitti.size(), size_t(5));
    // The camera looks along −X of the os1 frame.
    const Eigen::Vector3d forward = r.camera_to_lidar.linear() * Eigen::Vector3d::UnitZ();
    QVERIFY((forward - Eigen::Vector3d(-1, 0, 0)).norm() < 1e-9);
  }

  void projects_and_unprojects_through_the_distortion() {
    const CameraModel cam = CameraModel::rellis();
    for (double u : {10.0, 500.0, 969.0, 1800.0})
      for (double v : {20.0, 624.0, 1150.0}) {
        const auto px = cam.project(cam.ray(u, v) * 7.0);
        QVERIFY(px);
        QVERIFY(std::abs(px->x() - u) < 1e-6 && std::abs(px->y() - v) < 1e-6);
      }
    QVERIFY(!cam.project(Eigen::Vector3d(0, 0, -1)));
  }

  void round_trips_split_lists() {
    const fs::path root(tmp_.path().toStdString() + "/splits");
    std::vector<uint32_t> frames(40);
    for (uint32_t i = 0; i < 40; ++i) frames[i] = i;
    write_splits(root, "00003", frames);
    const Splits s = read_splits(root);
    QCOMPARE(s.train.size(), size_t(30));
    QCOMPARE(s.val.size(), size_t(5));
    QCOMPARE(s.test.size(), size_t(5));
    QCOMPARE(s.val.front().scan.string(), std::string("00003/os1_cloud_node_kitti_bin/000030.bin"));
    QCOMPARE(s.val.front().label.string(), std::string("00003/os1_cloud_node_semantickitti_label_id/000030.label"));
  }

  // ---- bad input: each names the file and the problem ----------------------

  void rejects_a_scan_whose_size_is_not_a_multiple_of_16() {
    fresh_sequence(2);
    test::write_bytes(scan_file(1), std::string(16 * 5 + 7, '\0'));
    WILDOCC_EXPECT_DATA_ERROR(Sequence::open(seq_).load_scan(1), "000001.bin: size 87 bytes is not a multiple of 16");
  }

  void rejects_a_label_count_different_from_the_record_count() {
    fresh_sequence(2);
    test::write_bytes(label_file(0), std::string(4 * 95, '\0'));
    WILDOCC_EXPECT_DATA_ERROR(Sequence::open(seq_).load_scan(0), "000000.label: 95 labels for 96 records");
  }

  void rejects_nan_and_infinite_coordinates() {
    for (float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
      fresh_sequence(1);
      std::string bytes = test::read_bytes(scan_file(0));
      std::memcpy(bytes.data() + 16 * 5 + 4, &bad, 4);
      test::write_bytes(scan_file(0), bytes);
      WILDOCC_EXPECT_DATA_ERROR(Sequence::open(seq_).load_scan(0), "record 5 has a NaN or infinite value");
    }
  }

  void rejects_a_pose_line_without_12_numbers() {
    fresh_sequence(2);
    test::write_bytes(seq_ / "poses.txt", "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 0 0 1 0 0 0 0 1\n");
    WILDOCC_EXPECT_DATA_ERROR(Sequence::open(seq_), "poses.txt: line 2: expected 12 numbers (3×4 [R|t]), found 11");
    test::write_bytes(seq_ / "poses.txt", "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 0 0 1 0 x 0 0 1 0\n");
    WILDOCC_EXPECT_DATA_ERROR(Sequence::open(seq_), "line 2: 'x' is not a number");
  }

  void rejects_a_pose_count_different_from_the_scan_count() {
    fresh_sequence(3);
    test::write_bytes(seq_ / "poses.txt", "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 0 0 1 0 0 0 0 1 0\n");
    WILDOCC_EXPECT_DATA_ERROR(Sequence::open(seq_), "2 poses for 3 scans");
  }

  void rejects_unknown_class_ids() {
    fresh_sequence(1);
    std::string bytes = test::read_bytes(label_file(0));
    const uint32_t unknown = 77;
    std::memcpy(bytes.data() + 4 * 4, &unknown, 4);
    test::write_bytes(label_file(0), bytes);
    WILDOCC_EXPECT_DATA_ERROR(Sequence::open(seq_).load_scan(0), "record 4 has class id 77, unknown to ontology RELLIS-3D");
  }

  void rejects_missing_folders_and_files() {
    WILDOCC_EXPECT_DATA_ERROR(Sequence::open(fs::path(tmp_.path().toStdString()) / "nowhere"),
                              "sequence folder does not exist");
    fresh_sequence(1);
    fs::remove_all(seq_ / layout::kScansDir);
    WILDOCC_EXPECT_DATA_ERROR(Sequence::open(seq_), "os1_cloud_node_kitti_bin: scans folder is missing");
    fresh_sequence(1);
    fs::remove(seq_ / "poses.txt");
    WILDOCC_EXPECT_DATA_ERROR(Sequence::open(seq_), "poses.txt: missing");
    fresh_sequence(2);
    fs::remove(label_file(1));
    const Sequence seq = Sequence::open(seq_);
    QVERIFY(!seq.problems().empty());
    WILDOCC_EXPECT_DATA_ERROR(seq.load_scan(1), "000001.label: missing label file");
  }

  void reads_an_unlabelled_sequence_and_says_so() {
    fresh_sequence(2);
    fs::remove_all(seq_ / layout::kLabelsDir);
    const Sequence seq = Sequence::open(seq_);
    QVERIFY(!seq.has_labels());
    QVERIFY(!seq.load_scan(0).labelled);
    QCOMPARE(seq.problems().size(), size_t(1));
  }

  // A malformed calibration file is a problem naming what it disables, and
  // its value is not replaced by a default.
  void malformed_calibration_is_a_problem_not_a_default() {
    auto has = [](const Sequence& seq, const std::string& a, const std::string& b) {
      for (const auto& p : seq.problems())
        if (p.find(a) != std::string::npos && p.find(b) != std::string::npos) return true;
      return false;
    };
    fresh_sequence(1);
    test::write_bytes(seq_ / "camera_info.txt", "2813.6 2808.3 969.2\n");
    const Sequence bad_info = Sequence::open(seq_);
    QVERIFY(!bad_info.calibration().has_camera_info && !bad_info.calibration().camera_ready());
    QVERIFY(has(bad_info, "camera_info.txt: expected 4 numbers (fx fy cx cy), found 3", "camera overlay"));
    fs::remove(seq_ / "camera_info.txt");
    QVERIFY(has(Sequence::open(seq_), "camera_info.txt not found", "disabled"));
    test::write_bytes(seq_ / "transforms.yaml", "other_key:\n  q: {w: 1, x: 0, y: 0, z: 0}\n");
    const Sequence bad_transform = Sequence::open(seq_);
    QVERIFY(!bad_transform.calibration().has_camera_transform);
    QVERIFY(has(bad_transform, "missing key 'os1_cloud_node-pylon_camera_node'", "disabled"));
    test::write_bytes(seq_ / "calib.txt", "P0: 1 0 0\n");
    QVERIFY(has(Sequence::open(seq_), "calib.txt: line 1: expected 12 numbers, found 3", ""));
  }
};

QTEST_APPLESS_MAIN(TestRellisIo)
#include "test_rellis_io.moc"
