// A RELLIS-3D download as its zips unpack: dataset roots and split lists as
// inputs, calibration found in the sibling roots (and every way it can be
// wrong), and the published WildOcc labels (wildocc-v1) as a format.
#include <QtTest/QtTest>

#include <random>

#include "core/common/progress.h"
#include "core/formats/labels_folder.h"
#include "core/formats/occupancy_io.h"
#include "core/grid/grid_remap.h"
#include "core/ontology/ontology.h"
#include "core/rellis/dataset.h"
#include "core/rellis/layout.h"
#include "core/rellis/sequence_report.h"
#include "tests/support/test_support.h"

using namespace wildocc;
namespace fs = std::filesystem;

namespace {
bool mentions(const std::vector<std::string>& lines, const std::string& a, const std::string& b = "") {
  for (const auto& l : lines)
    if (l.find(a) != std::string::npos && l.find(b) != std::string::npos) return true;
  return false;
}

// Every class, ignore included, at random voxels of the paper grid.
OccupancyGrid random_grid(uint32_t seed) {
  OccupancyGrid g(GridSpec::paper_default().dims);
  std::mt19937 rng(seed);
  const uint8_t classes[] = {0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8, 255};
  for (auto& l : g.labels()) l = classes[rng() % std::size(classes)];
  return g;
}
}  // namespace

class TestDataset : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;
  fs::path out_, root_;  // out_/Rellis-3D is root_, out_/Rellis_3D the extrinsics

  // A fresh copy of the release, to break one way.
  fs::path copy_release(const std::string& name) {
    const fs::path copy = fs::path(tmp_.path().toStdString()) / name;
    fs::copy(out_, copy, fs::copy_options::recursive);
    return copy;
  }

 private slots:
  void initTestCase() {
    out_ = fs::path(tmp_.path().toStdString()) / "release";
    root_ = test::synthesize_release(out_, 2, 8);
  }

  void the_stand_in_is_laid_out_as_the_zips_unpack() {
    QVERIFY(fs::exists(out_ / "Rellis_3D/00000" / layout::kCameraTransform));
    QVERIFY(fs::exists(out_ / "Rellis_3D/00001" / layout::kVelodyneTransform));
    QVERIFY(!fs::exists(root_ / "00000" / layout::kCameraTransform));
    QVERIFY(!fs::exists(root_ / "00000" / layout::kCameraDistortion));
    const std::string poses = test::read_bytes(root_ / "00000" / layout::kPoses);
    QVERIFY(!poses.empty() && poses.back() != '\n');
    const std::string test_list = test::read_bytes(root_ / "pt_test.lst");
    QVERIFY(!test_list.empty() && test_list.back() != '\n');
  }

  void a_root_a_sequence_and_a_split_are_inputs() {
    const DatasetSelection all = select_dataset(root_.string());
    QVERIFY(all.whole_root);
    QCOMPARE(all.sequences.size(), size_t(2));
    QCOMPARE(all.sequences[1].name, std::string("00001"));
    QVERIFY(!all.sequences[0].frames);

    const DatasetSelection one = select_dataset((root_ / "00001").string());
    QVERIFY(!one.whole_root);
    QCOMPARE(one.sequences.size(), size_t(1));

    // 8 scans a sequence: train 0-5, val 6, test 7 (SPEC §4 fractions); the
    // test list's last line has no newline and still counts.
    const DatasetSelection test = select_dataset(root_.string() + "@pt_test.lst");
    QCOMPARE(test.sequences.size(), size_t(2));
    QCOMPARE(*test.sequences[0].frames, (std::set<uint32_t>{7}));
    QCOMPARE(*test.sequences[1].frames, (std::set<uint32_t>{7}));
    QCOMPARE(*select_dataset(root_.string() + "@train").sequences[1].frames, (std::set<uint32_t>{0, 1, 2, 3, 4, 5}));
    QCOMPARE(select_dataset((root_ / "00001").string() + "/@val").sequences.at(0).name, std::string("00001"));
    const DatasetSelection seq_split = select_dataset((root_ / "00001").string() + "@val");
    QCOMPARE(seq_split.sequences.size(), size_t(1));
    QCOMPARE(*seq_split.sequences[0].frames, (std::set<uint32_t>{6}));
  }

  void bad_inputs_are_named() {
    WILDOCC_EXPECT_DATA_ERROR(select_dataset((root_ / "nope").string()), "folder does not exist");
    WILDOCC_EXPECT_DATA_ERROR(select_dataset(out_.string()), "neither a sequence folder");
    WILDOCC_EXPECT_DATA_ERROR(select_dataset(root_.string() + "@pt_nope.lst"), "split list does not exist");
    const fs::path odd = copy_release("odd_split") / "Rellis-3D";
    test::write_bytes(odd / "bad.lst", "00000/os1_cloud_node_kitti_bin/000001.bin\n");
    WILDOCC_EXPECT_DATA_ERROR(select_dataset(odd.string() + "@bad.lst"), "line 1: expected");
    test::write_bytes(odd / "other.lst",
                      "00009/os1_cloud_node_kitti_bin/000001.bin 00009/os1_cloud_node_semantickitti_label_id/000001.label");
    WILDOCC_EXPECT_DATA_ERROR(select_dataset(odd.string() + "@other.lst"), "names sequence 00009");
    test::write_bytes(odd / "far.lst",
                      "00000/os1_cloud_node_kitti_bin/000099.bin 00000/os1_cloud_node_semantickitti_label_id/000099.label");
    const DatasetSelection far = select_dataset(odd.string() + "@far.lst");
    const Sequence seq = far.open(0, Ontology::default_ontology());
    WILDOCC_EXPECT_DATA_ERROR(far.scans_of(0, seq), "names frame 99 of sequence 00000");
  }

  void extrinsics_come_from_the_sibling_root_per_sequence() {
    const DatasetSelection d = select_dataset(root_.string());
    const Sequence s0 = d.open(0, Ontology::default_ontology()), s1 = d.open(1, Ontology::default_ontology());
    QVERIFY(s0.problems().empty());
    QVERIFY(s0.calibration().camera_ready());
    QCOMPARE(s0.calibration().sources.at("camera_to_lidar"), out_ / "Rellis_3D/00000" / layout::kCameraTransform);
    QCOMPARE(s1.calibration().sources.at("camera_to_lidar"), out_ / "Rellis_3D/00001" / layout::kCameraTransform);
    QCOMPARE(s0.calibration().sources.at("camera_info"), root_ / "00000" / layout::kCameraInfo);
    QVERIFY(!s0.calibration().sources.count("camera_distortion"));  // the release's values, as its tools have them
    // Each sequence has its own mount, and it is the one in its own file.
    const Eigen::Isometry3d own1 = read_transform_yaml(out_ / "Rellis_3D/00001" / layout::kCameraTransform, layout::kCameraTransformKey);
    QVERIFY((s1.calibration().camera_to_lidar.matrix() - own1.matrix()).norm() < 1e-9);
    QVERIFY((s0.calibration().camera_to_lidar.matrix() - s1.calibration().camera_to_lidar.matrix()).norm() > 1e-3);
  }

  void missing_extrinsics_are_a_problem_naming_what_they_disable() {
    const fs::path copy = copy_release("missing");
    fs::remove(copy / "Rellis_3D/00001" / layout::kCameraTransform);
    const Sequence s = Sequence::open(copy / "Rellis-3D/00001", Ontology::default_ontology());
    QVERIFY(!s.calibration().camera_ready());
    QVERIFY(mentions(s.problems(), "transforms.yaml not found", "camera overlay and OFFOcc's camera and fusion branches disabled"));
    QVERIFY(mentions(s.problems(), (copy / "Rellis_3D/00001").string()));  // says where it looked
    // The other sequence is untouched.
    QVERIFY(Sequence::open(copy / "Rellis-3D/00000", Ontology::default_ontology()).problems().empty());
  }

  void duplicated_extrinsics_with_other_values_are_a_problem() {
    const fs::path copy = copy_release("duplicated");
    Eigen::Isometry3d other = Eigen::Isometry3d::Identity();
    other.translation() = Eigen::Vector3d(1, 2, 3);
    write_transform_yaml(copy / "Rellis-3D/00000" / layout::kCameraTransform, layout::kCameraTransformKey, other);
    const Sequence s = Sequence::open(copy / "Rellis-3D/00000", Ontology::default_ontology());
    QVERIFY(mentions(s.problems(), (copy / "Rellis_3D/00000/transforms.yaml").string(), "differs from"));
    // The same values twice are a note, not a problem.
    fs::copy_file(copy / "Rellis_3D/00001" / layout::kCameraTransform, copy / "Rellis-3D/00001" / layout::kCameraTransform);
    const Sequence same = Sequence::open(copy / "Rellis-3D/00001", Ontology::default_ontology());
    QVERIFY(same.problems().empty());
    QVERIFY(mentions(same.notes(), "the same camera_to_lidar"));
  }

  void malformed_extrinsics_are_a_problem_not_a_default() {
    const fs::path copy = copy_release("malformed");
    test::write_bytes(copy / "Rellis_3D/00000" / layout::kCameraTransform, "os1_cloud_node-pylon_camera_node: {q: [1, 2]}\n");
    const Sequence s = Sequence::open(copy / "Rellis-3D/00000", Ontology::default_ontology());
    QVERIFY(!s.calibration().has_camera_transform);
    QVERIFY(mentions(s.problems(), "Rellis_3D/00000/transforms.yaml", "disabled"));
  }

  void a_calib_root_is_searched_too() {
    const fs::path copy = copy_release("elsewhere");
    fs::rename(copy / "Rellis_3D", copy / "my-calibration");
    QVERIFY(!Sequence::open(copy / "Rellis-3D/00000", Ontology::default_ontology()).calibration().camera_ready());
    const Sequence s = Sequence::open(copy / "Rellis-3D/00000", Ontology::default_ontology(), {{copy / "my-calibration"}});
    QVERIFY(s.calibration().camera_ready());
    QCOMPARE(s.calibration().sources.at("camera_to_lidar"), copy / "my-calibration/00000" / layout::kCameraTransform);
  }

  void inspect_reads_only_the_split() {
    const DatasetSelection d = select_dataset(root_.string() + "@pt_test.lst");
    const Sequence seq = d.open(0, Ontology::default_ontology());
    SilentProgress quiet;
    QCOMPARE(inspect_sequence(seq, quiet, d.scans_of(0, seq)).scans, size_t(1));
  }

  void wildocc_v1_round_trips_exactly() {
    const GridSpec paper = GridSpec::paper_default();
    const Ontology& ontology = Ontology::default_ontology();
    const OccupancyGrid ours = random_grid(7);
    const fs::path file = fs::path(tmp_.path().toStdString()) / "v1.npy";
    write_occupancy(file, ours, OccupancyFormat::WildOccV1, paper, ontology);
    QCOMPARE(read_occupancy(file, OccupancyFormat::WildOccV1, paper, ontology), ours);
    // Read in its own grid it is the same voxels, indexed in the os1 frame.
    const OccupancyGrid raw_frame = read_occupancy(file, OccupancyFormat::WildOccV1, GridSpec::preset("wildocc-v1"), ontology);
    for (int k : {0, 17, 39}) {
      QCOMPARE(raw_frame.at(99, 99, k), ours.at(0, 0, k));
      QCOMPARE(raw_frame.at(0, 42, k), ours.at(99, 57, k));
    }
  }

  void wildocc_v1_files_hold_raw_ids_in_the_os1_frame() {
    // One tree voxel at ego (0, 0, 5) is row [99, 99, 5, 4] in the published layout.
    OccupancyGrid g(GridSpec::paper_default().dims);
    g.set(0, 0, 5, 2);
    const fs::path file = fs::path(tmp_.path().toStdString()) / "one.npy";
    write_occupancy(file, g, OccupancyFormat::WildOccV1, GridSpec::paper_default(), Ontology::default_ontology());
    QCOMPARE(test::read_bytes(file).substr(test::read_bytes(file).size() - 32),
             std::string("\x63\0\0\0\0\0\0\0\x63\0\0\0\0\0\0\0\x05\0\0\0\0\0\0\0\x04\0\0\0\0\0\0\0", 32));
    // Read as our own format, a raw id above 8 is refused, with the hint a user needs.
    g.set(3, 4, 5, 6);  // barrier → raw 27
    write_occupancy(file, g, OccupancyFormat::WildOccV1, GridSpec::paper_default(), Ontology::default_ontology());
    WILDOCC_EXPECT_DATA_ERROR(read_occupancy(file, OccupancyFormat::WildOcc, GridSpec::paper_default(), Ontology::default_ontology()),
                              "a published WildOcc label file reads as format wildocc-v1");
  }

  void grid_presets_and_unaligned_grids() {
    const GridSpec v2 = GridSpec::preset("wildocc-v2");
    QCOMPARE(v2.dims, (VoxelIndex{160, 160, 40}));
    QVERIFY(grids_aligned(GridSpec::paper_default(), GridSpec::preset("wildocc-v1")));
    GridSpec coarse = GridSpec::from_range({0, -10, -2, 20, 10, 6}, 0.4);
    QVERIFY(!grids_aligned(GridSpec::paper_default(), coarse));
    QVERIFY_EXCEPTION_THROWN(remap_grid(OccupancyGrid(coarse.dims), coarse, GridSpec::paper_default()), Error);
    // A v2 grid holds voxels the v1 grid cannot: writing them is refused, not cropped.
    OccupancyGrid wide(v2.dims);
    wide.set(150, 80, 10, 1);  // x = 30 m ahead
    WILDOCC_EXPECT_DATA_ERROR(write_occupancy(fs::path(tmp_.path().toStdString()) / "wide.npy", wide,
                                              OccupancyFormat::WildOccV1, v2, Ontology::default_ontology()),
                              "outside the wildocc-v1 grid");
    QVERIFY_EXCEPTION_THROWN(GridSpec::from_name_or_file("wildocc-v9"), Error);
  }

  void a_labels_folder_records_its_format() {
    const fs::path dir = fs::path(tmp_.path().toStdString()) / "published";
    fs::create_directories(dir);
    QVERIFY(!read_labels_folder(dir).format);
    record_labels_folder(dir, OccupancyFormat::WildOccV1, GridSpec::paper_default());
    const LabelsFolder f = read_labels_folder(dir);
    QCOMPARE(*f.format, OccupancyFormat::WildOccV1);
    QVERIFY(f.grid->same_geometry(GridSpec::preset("wildocc-v1")));
    test::write_bytes(dir / "grid.yaml", "format: wildocc-v7\ngrid: {range: [0, -10, -2, 20, 10, 6], voxel_size: 0.2}\n");
    WILDOCC_EXPECT_DATA_ERROR(read_labels_folder(dir), "unknown occupancy format");
  }
};

QTEST_GUILESS_MAIN(TestDataset)
#include "test_dataset.moc"
