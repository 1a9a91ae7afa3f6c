// A folder's grid.yaml records the grid its files lie on, and every reader
// honours it (issue 35, item 3): `convert` reads the folder on it and moves
// the voxels into an aligned output grid; the OFFOcc dataset (train, infer,
// the baselines) moves its labels into the model's grid, or refuses a labels
// folder whose grid is not aligned with it. A folder written with `generate
// --grid wildocc-v1` has the paper grid's dimensions: read index by index on
// the paper grid it came out mirrored in i and j, without an error.
#include <QtTest/QtTest>

#include <filesystem>

#include "core/common/progress.h"
#include "core/formats/labels_folder.h"
#include "core/formats/occupancy_convert.h"
#include "core/formats/occupancy_io.h"
#include "core/ontology/ontology.h"
#include "core/rellis/layout.h"
#include "tests/support/test_support.h"
#ifdef WILDOCC_HAVE_TORCH
#include "core/offocc/dataset.h"
#include "core/rellis/sequence.h"
#endif

using namespace wildocc;
namespace fs = std::filesystem;

namespace {
const Ontology& ontology() { return Ontology::default_ontology(); }

// A grid with voxel (1, 2, 3) grass and (4, 5, 6) tree.
OccupancyGrid two_voxels(const GridSpec& grid) {
  OccupancyGrid g(grid.dims);
  g.set(1, 2, 3, 1);
  g.set(4, 5, 6, 2);
  return g;
}

// Frame stems → a folder of wildocc files on `grid`, recorded in its grid.yaml.
void write_folder(const fs::path& dir, const GridSpec& grid, const std::vector<std::string>& stems) {
  fs::create_directories(dir);
  for (const std::string& stem : stems)
    write_occupancy(dir / (stem + ".npy"), two_voxels(grid), OccupancyFormat::WildOcc, grid, ontology());
  record_labels_folder(dir, OccupancyFormat::WildOcc, grid);
}

// The paper grid's voxel for a wildocc-v1 voxel (docs/formats.md).
size_t paper_voxel_of_v1(int i, int j, int k) { return GridSpec::paper_default().linear_index(99 - i, 99 - j, k); }
}  // namespace

class TestRecordedGrids : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;
  fs::path path(const std::string& name) const { return fs::path(tmp_.path().toStdString()) / name; }

 private slots:
  void convert_reads_a_folder_on_its_recorded_grid() {
    const GridSpec v1 = GridSpec::preset("wildocc-v1"), paper = GridSpec::paper_default();
    write_folder(path("v1-grid"), v1, {"000000"});
    SilentProgress quiet;
    OccupancyConversion c;
    c.to = OccupancyFormat::Occ3D;
    QCOMPARE(convert_occupancy(path("v1-grid"), path("v1-occ3d"), c, ontology(), quiet), size_t(1));
    // The grid written is the input's: it used to be recorded as the paper grid.
    QVERIFY(read_labels_folder(path("v1-occ3d")).grid->same_geometry(v1));
    QCOMPARE(read_occupancy(path("v1-occ3d/000000.npz"), OccupancyFormat::Occ3D, v1, ontology()).labels(),
             two_voxels(v1).labels());
    // Into the paper grid (aligned): the voxels move.
    c.to_grid = paper;
    QCOMPARE(convert_occupancy(path("v1-grid"), path("paper-occ3d"), c, ontology(), quiet), size_t(1));
    QVERIFY(read_labels_folder(path("paper-occ3d")).grid->same_geometry(paper));
    const OccupancyGrid g = read_occupancy(path("paper-occ3d/000000.npz"), OccupancyFormat::Occ3D, paper, ontology());
    QCOMPARE(g.labels()[paper_voxel_of_v1(1, 2, 3)], uint8_t(1));
    QCOMPARE(g.labels()[paper_voxel_of_v1(4, 5, 6)], uint8_t(2));
    QCOMPARE(g.labels()[paper.linear_index(1, 2, 3)], kEmpty);
    // A --grid naming another grid than the record is refused.
    c.to_grid.reset();
    c.grid = paper;
    WILDOCC_EXPECT_DATA_ERROR(convert_occupancy(path("v1-grid"), path("refused"), c, ontology(), quiet),
                              "v1-grid/grid.yaml: records the grid " + v1.describe() + ", but --grid names " +
                                  paper.describe());
  }

  // A larger aligned grid: its voxels outside the source are unknown (255), not free.
  void voxels_the_source_lacks_are_ignore() {
    const GridSpec paper = GridSpec::paper_default(), wide = GridSpec::preset("wildocc-v2");
    const FolderGridReader reader(paper, wide);
    write_folder(path("paper-grid"), paper, {"000000"});
    const OccupancyGrid g = reader.read(path("paper-grid/000000.npy"), OccupancyFormat::WildOcc, ontology());
    QCOMPARE(g.dims(), wide.dims);
    QCOMPARE(g.at(1, 2 + 30, 3), uint8_t(1));  // y from −10 in paper, from −16 in v2: 30 voxels on
    QCOMPARE(g.at(50, 50, 5), kEmpty);        // inside the paper grid, free
    QCOMPARE(g.at(150, 50, 5), kIgnore);      // x 30 m: beyond the paper grid
    WILDOCC_EXPECT_DATA_ERROR(folder_grid_reader(path("paper-grid"), std::nullopt,
                                                 GridSpec::from_range({0.1, -10, -2, 20.1, 10, 6}, 0.2), "the model's grid"),
                              "grid.yaml: records the grid");
  }

#ifdef WILDOCC_HAVE_TORCH
  // train, infer and the baselines read their labels through the dataset.
  void the_offocc_dataset_reads_labels_on_their_recorded_grid() {
    const fs::path sequence = test::synthesize_plot(path("world"), 2, 240, 150);
    const Sequence seq = Sequence::open(sequence);
    std::vector<std::string> stems;
    for (size_t i = 0; i < seq.size(); ++i) stems.push_back(layout::frame_name(seq.frame(i)));
    const GridSpec paper = GridSpec::paper_default(), v1 = GridSpec::preset("wildocc-v1");
    write_folder(path("labels-v1-grid"), v1, stems);
    const OffoccConfig config = OffoccConfig::tiny();
    const OffoccDataset data({DataSource{sequence, path("labels-v1-grid"), std::nullopt}}, config, paper);
    QVERIFY(data.size() > 0);
    const std::vector<uint8_t> labels = data.labels_of(0);
    QCOMPARE(labels[paper_voxel_of_v1(1, 2, 3)], uint8_t(1));
    QCOMPARE(labels[paper_voxel_of_v1(4, 5, 6)], uint8_t(2));
    QCOMPARE(labels[paper.linear_index(1, 2, 3)], kEmpty);
    // A labels folder on a grid whose voxels are not the model's is refused.
    write_folder(path("labels-shifted"), GridSpec::from_range({0.1, -10, -2, 20.1, 10, 6}, 0.2), stems);
    WILDOCC_EXPECT_DATA_ERROR(OffoccDataset({DataSource{sequence, path("labels-shifted"), std::nullopt}}, config, paper),
                              "labels-shifted/grid.yaml: records the grid");
  }
#endif
};

QTEST_GUILESS_MAIN(TestRecordedGrids)
#include "test_recorded_grids.moc"
