// Occupancy formats of SPEC §3: every one round-trips; bad files are rejected
// with a message naming the file; numpy reads what we write and vice versa.
#include <QtTest/QtTest>
#include <cstdlib>

#include "core/formats/npy.h"
#include "core/formats/npz.h"
#include "core/formats/occupancy_convert.h"
#include "core/formats/occupancy_io.h"
#include "core/common/progress.h"
#include "core/ontology/ontology.h"
#include "tests/support/test_support.h"

using namespace wildocc;
namespace fs = std::filesystem;

namespace {
GridSpec small_grid() { return GridSpec::from_range({0, -2, -1, 4, 2, 1.4}, 0.2); }  // 20×20×12

OccupancyGrid random_grid(const GridSpec& spec, unsigned seed) {
  OccupancyGrid grid(spec.dims);
  std::srand(seed);
  const uint8_t labels[] = {1, 2, 3, 4, 5, 6, 7, 8, 255};
  for (auto& l : grid.labels())
    if (std::rand() % 7 == 0) l = labels[std::rand() % 9];
  return grid;
}

void write_rows(const fs::path& file, const std::string& dtype, std::vector<size_t> shape, const std::vector<int64_t>& rows) {
  if (dtype == "<i4") {
    std::vector<int32_t> narrow(rows.begin(), rows.end());
    write_npy(file, make_npy(dtype, std::move(shape), narrow));
  } else {
    write_npy(file, make_npy(dtype, std::move(shape), rows));
  }
}
}  // namespace

class TestOccupancyFormats : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;
  fs::path path(const std::string& name) { return fs::path(tmp_.path().toStdString()) / name; }
  const Ontology& ontology() { return Ontology::default_ontology(); }

 private slots:
  void grid_spec_defaults_to_the_paper() {
    const GridSpec g = GridSpec::paper_default();
    QCOMPARE(g.dims, (VoxelIndex{100, 100, 40}));
    QCOMPARE(g.max().x(), 20.0);
    QCOMPARE(*g.voxel_of({0.1, -9.9, -1.9}), (VoxelIndex{0, 0, 0}));
    QCOMPARE(*g.voxel_of({19.99, 9.99, 5.99}), (VoxelIndex{99, 99, 39}));
    QVERIFY(!g.voxel_of({20.0, 0, 0}));
    QCOMPARE(g.linear_index(1, 2, 3), size_t((1 * 100 + 2) * 40 + 3));
    QCOMPARE(g.unravel(g.linear_index(7, 8, 9)), (VoxelIndex{7, 8, 9}));
    // ego +x is the camera's view direction: −X of the os1 frame.
    QVERIFY((g.sensor_to_ego * Eigen::Vector3d(-5, 1, 0) - Eigen::Vector3d(5, -1, 0)).norm() < 1e-12);
    QVERIFY_EXCEPTION_THROWN(GridSpec::from_range({0, 0, 0, 1.05, 1, 1}, 0.2), Error);
  }

  void grid_spec_round_trips_through_yaml() {
    GridSpec g = small_grid();
    test::write_bytes(path("grid.yaml"), g.to_yaml());
    QVERIFY(GridSpec::from_yaml_file(path("grid.yaml")).same_geometry(g));
  }

  void every_format_round_trips() {
    const GridSpec spec = small_grid();
    OccupancyGrid grid = random_grid(spec, 7);
    const struct {
      OccupancyFormat format;
      const char* file;
    } cases[] = {{OccupancyFormat::WildOcc, "a.npy"},  {OccupancyFormat::NuScenes, "b.npy"},
                 {OccupancyFormat::SemanticKitti, "c.label"}, {OccupancyFormat::Occ3D, "d.npz"},
                 {OccupancyFormat::Ply, "e.ply"},     {OccupancyFormat::Pcd, "f.pcd"}};
    for (const auto& c : cases) {
      write_occupancy(path(c.file), grid, c.format, spec, ontology());
      const OccupancyGrid back = read_occupancy(path(c.file), c.format, spec, ontology());
      if (back.labels() != grid.labels()) QFAIL(("labels differ after a round trip through " + format_name(c.format)).c_str());
    }
  }

  void masks_round_trip_through_occ3d_and_semantickitti() {
    const GridSpec spec = small_grid();
    OccupancyGrid grid = random_grid(spec, 9);
    std::vector<uint8_t> a(grid.size()), b(grid.size());
    for (size_t v = 0; v < grid.size(); ++v) {
      a[v] = v % 3 == 0;
      b[v] = v % 5 == 0;
    }
    grid.set_mask("mask_lidar", a);
    grid.set_mask("mask_camera", b);
    write_occupancy(path("m.npz"), grid, OccupancyFormat::Occ3D, spec, ontology());
    QCOMPARE(read_occupancy(path("m.npz"), OccupancyFormat::Occ3D, spec, ontology()), grid);
    OccupancyGrid kitti = random_grid(spec, 10);
    kitti.set_mask("invalid", a);
    kitti.set_mask("occluded", b);
    write_occupancy(path("k/000001.label"), kitti, OccupancyFormat::SemanticKitti, spec, ontology());
    OccupancyGrid expected = kitti;  // the invalid voxels read as ignore (SemanticKITTI leaves them out)
    for (size_t v = 0; v < expected.size(); ++v)
      if (a[v]) expected.labels()[v] = kIgnore;
    QCOMPARE(read_occupancy(path("k/000001.bin"), OccupancyFormat::SemanticKitti, spec, ontology()), expected);
  }

  void nuscenes_rows_are_z_first_and_semantickitti_bits_msb_first() {
    const GridSpec spec = small_grid();
    OccupancyGrid grid(spec.dims);
    grid.set(0, 0, 0, 2);
    grid.set(3, 4, 5, 6);
    write_occupancy(path("z.npy"), grid, OccupancyFormat::NuScenes, spec, ontology());
    const NpyArray rows = read_npy(path("z.npy"));
    QCOMPARE(rows.shape, (std::vector<size_t>{2, 4}));
    const int64_t* r = rows.as<int64_t>();
    QCOMPARE((std::vector<int64_t>(r + 4, r + 8)), (std::vector<int64_t>{5, 4, 3, 6}));
    write_occupancy(path("bits/000000.bin"), grid, OccupancyFormat::SemanticKitti, spec, ontology());
    const std::string bits = test::read_bytes(path("bits/000000.bin"));
    QCOMPARE(bits.size(), (grid.size() + 7) / 8);
    QCOMPARE(static_cast<uint8_t>(bits[0]), uint8_t(0x80));
  }

  void label_zero_in_a_wildocc_file_means_noise() {
    write_rows(path("zero.npy"), "<i8", {1, 4}, {1, 2, 3, 0});
    const OccupancyGrid g = read_occupancy(path("zero.npy"), OccupancyFormat::WildOcc, small_grid(), ontology());
    QCOMPARE(int(g.at(1, 2, 3)), 255);
  }

  void rejects_bad_npy_files() {
    const GridSpec spec = small_grid();
    write_rows(path("i4.npy"), "<i4", {1, 4}, {1, 2, 3, 1});
    WILDOCC_EXPECT_DATA_ERROR(read_occupancy(path("i4.npy"), OccupancyFormat::WildOcc, spec, ontology()),
                              "i4.npy: dtype is <i4, expected int64 (<i8)");
    write_rows(path("shape.npy"), "<i8", {2, 3}, {1, 2, 3, 1, 2, 3});
    WILDOCC_EXPECT_DATA_ERROR(read_occupancy(path("shape.npy"), OccupancyFormat::WildOcc, spec, ontology()),
                              "shape.npy: shape is (2, 3), expected (n, 4)");
    write_rows(path("outside.npy"), "<i8", {2, 4}, {1, 2, 3, 1, 20, 0, 0, 1});
    WILDOCC_EXPECT_DATA_ERROR(read_occupancy(path("outside.npy"), OccupancyFormat::WildOcc, spec, ontology()),
                              "outside.npy: row 1: voxel (20, 0, 0) is outside the 20×20×12 grid");
    write_rows(path("negative.npy"), "<i8", {1, 4}, {-1, 0, 0, 1});
    WILDOCC_EXPECT_DATA_ERROR(read_occupancy(path("negative.npy"), OccupancyFormat::WildOcc, spec, ontology()),
                              "is outside the");
    write_rows(path("class.npy"), "<i8", {1, 4}, {1, 1, 1, 42});
    WILDOCC_EXPECT_DATA_ERROR(read_occupancy(path("class.npy"), OccupancyFormat::WildOcc, spec, ontology()),
                              "row 0: class id 42 is not an occupancy class");
    test::write_bytes(path("trunc.npy"), serialize_npy(make_npy("<i8", {3, 4}, std::vector<int64_t>(12))).substr(0, 140));
    WILDOCC_EXPECT_DATA_ERROR(read_occupancy(path("trunc.npy"), OccupancyFormat::WildOcc, spec, ontology()), "trunc.npy: data is");
    test::write_bytes(path("junk.npy"), "not numpy at all");
    WILDOCC_EXPECT_DATA_ERROR(read_occupancy(path("junk.npy"), OccupancyFormat::WildOcc, spec, ontology()), "bad magic");
    WILDOCC_EXPECT_DATA_ERROR(read_occupancy(path("none.npy"), OccupancyFormat::WildOcc, spec, ontology()), "does not exist");
  }

  void rejects_bad_occ3d_and_semantickitti_files() {
    const GridSpec spec = small_grid();
    write_npz(path("shape.npz"), {{"semantics", make_npy("|u1", {20, 20, 11}, std::vector<uint8_t>(4400, 17))}});
    WILDOCC_EXPECT_DATA_ERROR(read_occupancy(path("shape.npz"), OccupancyFormat::Occ3D, spec, ontology()),
                              "semantics: shape is (20, 20, 11), the grid is (20, 20, 12)");
    write_npz(path("nosem.npz"), {{"mask_lidar", make_npy("|u1", {20, 20, 12}, std::vector<uint8_t>(4800))}});
    WILDOCC_EXPECT_DATA_ERROR(read_occupancy(path("nosem.npz"), OccupancyFormat::Occ3D, spec, ontology()), "no 'semantics'");
    test::write_bytes(path("short/000000.label"), std::string(100, '\0'));
    WILDOCC_EXPECT_DATA_ERROR(read_occupancy(path("short/000000.label"), OccupancyFormat::SemanticKitti, spec, ontology()),
                              "100 bytes, 4800 uint16 voxel labels need 9600");
  }

  void converts_a_folder() {
    const GridSpec spec = small_grid();
    for (unsigned s = 0; s < 3; ++s)
      write_occupancy(path("in/00000" + std::to_string(s) + ".npy"), random_grid(spec, s), OccupancyFormat::WildOcc, spec,
                      ontology());
    OccupancyConversion c{OccupancyFormat::WildOcc, OccupancyFormat::Occ3D, spec, {}};
    SilentProgress quiet;
    QCOMPARE(convert_occupancy(path("in"), path("out"), c, ontology(), quiet), size_t(3));
    QCOMPARE(read_occupancy(path("out/000002.npz"), OccupancyFormat::Occ3D, spec, ontology()).labels(),
             random_grid(spec, 2).labels());
  }

  void numpy_reads_what_we_write_and_we_read_what_numpy_writes() {
    const std::string python = test::python_with_numpy();
    if (python.empty())
      QFAIL("Debian's python3-numpy is missing: the cross-check needs it "
            "(it is in packaging/debian-packages.txt; packaging/install-deps.sh installs it)");
    const GridSpec spec = small_grid();
    OccupancyGrid grid = random_grid(spec, 3);
    write_occupancy(path("ours.npy"), grid, OccupancyFormat::WildOcc, spec, ontology());
    write_occupancy(path("ours.npz"), grid, OccupancyFormat::Occ3D, spec, ontology());
    const std::string script =
        "import numpy as np\n"
        "rows = np.load('" + path("ours.npy").string() + "')\n"
        "sem = np.load('" + path("ours.npz").string() + "')['semantics']\n"
        "assert rows.dtype == np.int64 and rows.shape[1] == 4\n"
        "dense = np.full(sem.shape, 17, np.uint8); dense[rows[:,0], rows[:,1], rows[:,2]] = rows[:,3]\n"
        "assert (dense == sem).all(), 'npy and npz disagree'\n"
        "np.save('" + path("theirs.npy").string() + "', rows[::-1].copy())\n"
        "np.savez_compressed('" + path("theirs.npz").string() + "', semantics=sem, mask_lidar=(sem != 17).astype(np.uint8))\n";
    test::write_bytes(path("check.py"), script);
    QCOMPARE(std::system((python + " " + path("check.py").string()).c_str()), 0);
    QCOMPARE(read_occupancy(path("theirs.npy"), OccupancyFormat::WildOcc, spec, ontology()).labels(), grid.labels());
    const OccupancyGrid npz = read_occupancy(path("theirs.npz"), OccupancyFormat::Occ3D, spec, ontology());
    QCOMPARE(npz.labels(), grid.labels());
    QVERIFY(npz.mask("mask_lidar"));
  }
};

QTEST_APPLESS_MAIN(TestOccupancyFormats)
#include "test_occupancy_formats.moc"
