// The CLI and the folders it reads and writes (issue 34): `infer`,
// `baseline` and `train --out` take the folder lock and leave hand-edited
// scans alone unless forced (fault 5); `eval` reads each folder on the grid
// its grid.yaml records (fault 15); `convert` and `eval --grid` honour the
// recorded grid (issue 35, item 3).
#include <QtTest/QtTest>

#include "core/formats/labels_folder.h"
#include "core/formats/npy.h"
#include "core/grid/grid_spec.h"
#include "core/ontology/ontology.h"
#include "tests/support/test_support.h"

using namespace wildocc;
namespace fs = std::filesystem;

namespace {
QString q(const fs::path& p) { return QString::fromStdString(p.string()); }

// A labels folder as the studio leaves it: scan 0's grid, edited by hand (its provenance beside it).
void write_hand_edited_folder(const fs::path& dir) {
  write_npy(dir / "000000.npy", make_npy("<i8", {1, 4}, std::vector<int64_t>{1, 2, 3, 1}));
  write_npy(dir / "000000_provenance.npz", make_npy("|u1", {1}, std::vector<uint8_t>{1}));  // only its name matters here
  record_labels_folder(dir, OccupancyFormat::WildOcc, GridSpec::paper_default());
}

// One scan, voxel (150, 5, 5) grass: inside a 40 m grid, outside the paper's 20 m.
void write_long_grid_folder(const fs::path& dir, const GridSpec& grid) {
  write_npy(dir / "000000.npy", make_npy("<i8", {2, 4}, std::vector<int64_t>{150, 5, 5, 1, 3, 4, 5, 2}));
  record_labels_folder(dir, OccupancyFormat::WildOcc, grid);
}
// One scan on the wildocc-v1 grid in our format (as `generate --grid wildocc-v1` writes it): voxel (1, 2, 3) grass.
void write_v1_grid_folder(const fs::path& dir) {
  write_npy(dir / "000000.npy", make_npy("<i8", {1, 4}, std::vector<int64_t>{1, 2, 3, 1}));
  record_labels_folder(dir, OccupancyFormat::WildOcc, GridSpec::preset("wildocc-v1"));
}

// The occupied voxels of a wildocc-format grid file read on `grid`.
std::vector<VoxelIndex> occupied(const fs::path& file, OccupancyFormat format, const GridSpec& grid) {
  const OccupancyGrid g = read_occupancy(file, format, grid, Ontology::default_ontology());
  std::vector<VoxelIndex> out;
  for (size_t v = 0; v < g.size(); ++v)
    if (g.labels()[v] != kEmpty && g.labels()[v] != kIgnore) out.push_back(grid.unravel(v));
  return out;
}
}  // namespace

class TestCliFolders : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;
  fs::path path(const std::string& name) { return fs::path(tmp_.path().toStdString()) / name; }
  using Result = test::ProcessResult;
  static Result run(const QStringList& args) { return test::run_cli(args); }

 private slots:
  void initTestCase() {
    QVERIFY2(!qEnvironmentVariable("WILDOCC_CLI").isEmpty(), "WILDOCC_CLI is not set");
    // The baselines read each scan's image too: a small synthetic sequence, two scans.
    const Result synth = run({"synth", "-q", "--out", q(path("world")), "--scans", "2", "--columns", "512", "--image-size",
                              "160x96", "--no-truth"});
    QVERIFY2(synth.code == 0, qPrintable(synth.output));
    fs::create_directories(path("seq-labels"));  // never read: the folders are refused first
  }

  // Fault 5: a mistyped --out replaced every NNNNNN.npy of a labels folder.
  void infer_baseline_and_train_refuse_a_folder_of_hand_edited_scans() {
    const fs::path labels = path("edited");
    write_hand_edited_folder(labels);
    const std::string before = test::read_bytes(labels / "000000.npy");
    test::write_bytes(path("ckpt/checkpoint.json"), "{}");  // never read: the folder is refused first
    const QStringList commands[] = {
        {"baseline", "empty", q(path("world/00000")), "--out", q(labels), "--quiet"},
        {"infer", q(path("ckpt")), q(path("world/00000")), "--out", q(labels), "--quiet"},
        {"train", "--train", q(path("world/00000")) + ":" + q(path("seq-labels")), "--out", q(labels), "--quiet"},
    };
    for (const QStringList& args : commands) {
      const Result r = run(args);
      QVERIFY2(r.code == 1 && r.output.contains("error: " + q(labels) + ": holds 1 scan edited by hand in the studio "
                                                "(000000_provenance.npz)"),
               qPrintable(args.join(' ') + " →\n" + r.output));
      QCOMPARE(test::read_bytes(labels / "000000.npy"), before);
    }
    const Result forced = run({"baseline", "empty", q(path("world/00000")), "--out", q(labels), "--quiet", "--force"});
    QVERIFY2(forced.code == 0 && forced.output.contains("2 scans of the empty baseline"), qPrintable(forced.output));
    QVERIFY(test::read_bytes(labels / "000000.npy") != before);
  }

  void infer_and_baseline_wait_their_turn_for_a_held_folder() {
    const fs::path out = path("held");
    fs::create_directories(out);
    const auto other = test::start_lock_holder(out);
    const Result baseline = run({"baseline", "empty", q(path("world/00000")), "--out", q(out), "--quiet"});
    QVERIFY2(baseline.code == 1 && baseline.output.contains("in use by wildocc generate (pid " + QString::number(other->processId())),
             qPrintable(baseline.output));
    QVERIFY(!fs::exists(out / "000000.npy"));
    test::write_bytes(path("ckpt2/checkpoint.json"), "{}");
    const Result infer = run({"infer", q(path("ckpt2")), q(path("world/00000")), "--out", q(out), "--quiet"});
    QVERIFY2(infer.code == 1 && infer.output.contains("in use by wildocc generate"), qPrintable(infer.output));
    other->kill();
    QVERIFY(other->waitForFinished(-1));
    const Result after = run({"baseline", "empty", q(path("world/00000")), "--out", q(out), "--quiet"});
    QVERIFY2(after.code == 0, qPrintable(after.output));
  }

  // Fault 15: eval read only the format from grid.yaml and scored on the
  // paper grid unless --grid named another.
  void eval_reads_each_folder_on_the_grid_its_grid_yaml_records() {
    const GridSpec longer = GridSpec::from_range({0, -10, -2, 40, 10, 6}, 0.2);
    write_long_grid_folder(path("long-truth"), longer);
    write_long_grid_folder(path("long-pred"), longer);
    const Result r = run({"eval", "-q", "--gt", q(path("long-truth")), "--pred", q(path("long-pred"))});
    QVERIFY2(r.code == 0 && r.output.contains("1 scans, 800000 voxels scored") && r.output.contains("geometry IoU  100.00"),
             qPrintable(r.output));
    // A --grid naming another grid than the record is refused (issue 35: it used to override it).
    const Result paper = run({"eval", "-q", "--gt", q(path("long-truth")), "--pred", q(path("long-pred")), "--grid", "paper"});
    QVERIFY2(paper.code == 1 && paper.output.contains("long-truth/grid.yaml: records the grid"), qPrintable(paper.output));
    // Two folders on two grids cannot be scored voxel by voxel.
    write_long_grid_folder(path("wide-pred"), GridSpec::from_range({0, -20, -2, 40, 20, 6}, 0.2));
    const Result two = run({"eval", "-q", "--gt", q(path("long-truth")), "--pred", q(path("wide-pred"))});
    QVERIFY2(two.code == 1 && two.output.contains("wide-pred/grid.yaml: records the grid") &&
                 two.output.contains("cannot be scored voxel by voxel"),
             qPrintable(two.output));
  }

  // Issue 35, item 3: --grid used to decide silently. On wildocc-v1 and the
  // paper grid (100×100×40 both) the scans read mirrored without an error.
  void eval_refuses_a_grid_that_contradicts_a_folders_record() {
    write_v1_grid_folder(path("v1-truth"));
    write_v1_grid_folder(path("v1-pred"));
    const Result ok = run({"eval", "-q", "--gt", q(path("v1-truth")), "--pred", q(path("v1-pred"))});
    QVERIFY2(ok.code == 0 && ok.output.contains("geometry IoU  100.00"), qPrintable(ok.output));
    const Result paper = run({"eval", "-q", "--gt", q(path("v1-truth")), "--pred", q(path("v1-pred")), "--grid", "paper"});
    QVERIFY2(paper.code == 1 && paper.output.contains("v1-truth/grid.yaml: records the grid") &&
                 paper.output.contains("--grid names") &&
                 paper.output.contains(QString::fromStdString(GridSpec::preset("wildocc-v1").describe())) &&
                 paper.output.contains(QString::fromStdString(GridSpec::paper_default().describe())),
             qPrintable(paper.output));
    // The same --grid as the record is no contradiction.
    const Result same = run({"eval", "-q", "--gt", q(path("v1-truth")), "--pred", q(path("v1-pred")), "--grid", "wildocc-v1"});
    QVERIFY2(same.code == 0, qPrintable(same.output));
    // A folder in the published wildocc-v1 format records its own preset and reads into any aligned grid.
    for (const char* name : {"pub-truth", "pub-pred"}) {
      write_npy(path(name) / "000000.npy", make_npy("<i8", {1, 4}, std::vector<int64_t>{1, 2, 3, 3}));  // raw 3: grass
      record_labels_folder(path(name), OccupancyFormat::WildOccV1, GridSpec::paper_default());
    }
    const Result published = run({"eval", "-q", "--gt", q(path("pub-truth")), "--pred", q(path("pub-pred")), "--grid", "paper"});
    QVERIFY2(published.code == 0 && published.output.contains("geometry IoU  100.00"), qPrintable(published.output));
  }

  // Issue 35, item 3: convert read a folder on the paper grid (or --grid)
  // whatever its grid.yaml recorded, and recorded that grid in the output.
  void convert_reads_a_folder_on_the_grid_its_grid_yaml_records() {
    const GridSpec v1 = GridSpec::preset("wildocc-v1"), paper = GridSpec::paper_default();
    write_v1_grid_folder(path("conv-in"));
    const Result same = run({"convert", "-q", q(path("conv-in")), q(path("conv-same")), "--to", "wildocc"});
    QVERIFY2(same.code == 0, qPrintable(same.output));
    const auto recorded = read_labels_folder(path("conv-same")).grid;
    QVERIFY2(recorded && recorded->same_geometry(v1), recorded ? recorded->describe().c_str() : "no grid.yaml");
    QCOMPARE(occupied(path("conv-same/000000.npy"), OccupancyFormat::WildOcc, v1), (std::vector<VoxelIndex>{{1, 2, 3}}));
    // Into the paper grid, aligned with it: the voxel moves (i = 99 − i_v1, j = 99 − j_v1).
    const Result moved = run({"convert", "-q", q(path("conv-in")), q(path("conv-paper")), "--to", "wildocc", "--to-grid", "paper"});
    QVERIFY2(moved.code == 0, qPrintable(moved.output));
    QVERIFY(read_labels_folder(path("conv-paper")).grid->same_geometry(paper));
    QCOMPARE(occupied(path("conv-paper/000000.npy"), OccupancyFormat::WildOcc, paper), (std::vector<VoxelIndex>{{98, 97, 3}}));
  }

  void convert_refuses_a_contradicting_grid_and_an_unaligned_one() {
    write_v1_grid_folder(path("conv-in2"));
    const Result paper = run({"convert", "-q", q(path("conv-in2")), q(path("conv-out2")), "--to", "wildocc", "--grid", "paper"});
    QVERIFY2(paper.code == 1 && paper.output.contains("error: ") &&
                 paper.output.contains("conv-in2/grid.yaml: records the grid " +
                                       QString::fromStdString(GridSpec::preset("wildocc-v1").describe())) &&
                 paper.output.contains("--grid names " + QString::fromStdString(GridSpec::paper_default().describe())),
             qPrintable(paper.output));
    QVERIFY(!fs::exists(path("conv-out2/000000.npy")));
    // Half a voxel off: no voxel of one is a voxel of the other.
    const GridSpec shifted = GridSpec::from_range({0.1, -10, -2, 20.1, 10, 6}, 0.2);
    test::write_bytes(path("shifted.yaml"), shifted.to_yaml());
    const Result off = run({"convert", "-q", q(path("conv-in2")), q(path("conv-out3")), "--to", "wildocc", "--to-grid",
                            q(path("shifted.yaml"))});
    QVERIFY2(off.code == 1 && off.output.contains("error: ") && off.output.contains("conv-in2/grid.yaml: the input's grid") &&
                 off.output.contains("is not aligned with --to-grid"),
             qPrintable(off.output));
    QVERIFY(!fs::exists(path("conv-out3/000000.npy")));
  }
};

int main(int argc, char** argv) {
  test::hold_lock_if_asked(argc, argv);
  QCoreApplication app(argc, argv);
  TestCliFolders test;
  return QTest::qExec(&test, argc, argv);
}
#include "test_cli_folders.moc"
