// `eval --split` scores the whole split or says why not (issue 35, item 5):
// a frame of the split without a truth grid (or a prediction) is an error
// listing it, or with allow_missing left out and counted; a split of one
// sequence is applied only to folders named after it; a dataset's split
// naming a sequence neither folder holds is refused.
#include <QtTest/QtTest>

#include <filesystem>

#include "core/common/progress.h"
#include "core/formats/occupancy_io.h"
#include "core/metrics/evaluate.h"
#include "core/ontology/ontology.h"
#include "core/rellis/layout.h"
#include "tests/support/test_support.h"

using namespace wildocc;
namespace fs = std::filesystem;

namespace {
void write_grids(const fs::path& dir, std::initializer_list<uint32_t> frames) {
  fs::create_directories(dir);
  for (uint32_t f : frames) {
    OccupancyGrid g(GridSpec::paper_default().dims);
    g.set(10, 10, 5, 2);
    write_occupancy(dir / (layout::frame_name(f) + ".npy"), g, OccupancyFormat::WildOcc, GridSpec::paper_default(),
                    Ontology::default_ontology());
  }
}

// Lines of a RELLIS-3D split list naming `frames` of `sequence`.
std::string split_lines(const std::string& sequence, std::initializer_list<uint32_t> frames) {
  std::string text;
  for (uint32_t f : frames)
    text += sequence + "/" + layout::kScansDir + "/" + layout::frame_name(f) + ".bin " + sequence +
            "/os1_cloud_node_semantickitti_label_id/" + layout::frame_name(f) + ".label\n";
  return text;
}
void write_split(const fs::path& file, const std::string& sequence, std::initializer_list<uint32_t> frames) {
  test::write_bytes(file, split_lines(sequence, frames));
}
}  // namespace

class TestEvalSplit : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;
  SilentProgress quiet_;
  fs::path dir() const { return fs::path(tmp_.path().toStdString()); }

  EvalResult eval(const fs::path& truth, const fs::path& pred, const fs::path& split, bool allow_missing = false) {
    EvalOptions o;
    o.split = split;
    o.allow_missing = allow_missing;
    return evaluate_folders(truth, pred, o, Ontology::default_ontology(), quiet_);
  }

 private slots:
  void a_split_frame_without_truth_is_listed_or_counted() {
    const fs::path truth = dir() / "a" / "00007" / "wildocc_truth", pred = dir() / "a" / "pred";
    write_grids(truth, {0, 1, 2, 3});
    write_grids(pred, {0, 1, 2, 3});
    write_split(dir() / "a.lst", "00007", {0, 1, 5, 6});
    WILDOCC_EXPECT_DATA_ERROR(eval(truth, pred, dir() / "a.lst"), "2 of its 4 frames have no truth grid");
    WILDOCC_EXPECT_DATA_ERROR(eval(truth, pred, dir() / "a.lst"), "000005, 000006");
    const EvalResult some = eval(truth, pred, dir() / "a.lst", true);
    QCOMPARE(some.scans, size_t(2));
    QCOMPARE(some.split_frames_missing, size_t(2));
    QVERIFY(format_eval_table(some, Ontology::default_ontology()).find("2 frames of the split left out") !=
            std::string::npos);
    write_split(dir() / "whole.lst", "00007", {0, 1, 2});
    QCOMPARE(eval(truth, pred, dir() / "whole.lst").scans, size_t(3));
  }

  void a_split_frame_without_prediction_is_listed() {
    const fs::path truth = dir() / "b" / "00007" / "wildocc_truth", pred = dir() / "b" / "pred";
    write_grids(truth, {0, 1, 2});
    write_grids(pred, {0, 1});
    write_split(dir() / "b.lst", "00007", {0, 2});
    WILDOCC_EXPECT_DATA_ERROR(eval(truth, pred, dir() / "b.lst"), "1 of its 2 frames have no prediction");
    QCOMPARE(eval(truth, pred, dir() / "b.lst", true).scans, size_t(1));
  }

  void a_split_of_another_sequence_is_refused() {
    const fs::path truth = dir() / "c" / "truth", pred = dir() / "c" / "pred";
    write_grids(truth, {0, 1});
    write_grids(pred, {0, 1});
    write_split(dir() / "c.lst", "00003", {0, 1});
    WILDOCC_EXPECT_DATA_ERROR(eval(truth, pred, dir() / "c.lst"), "names sequence 00003");
    const fs::path named = dir() / "c" / "00003";  // a folder named after the split's sequence
    write_grids(named, {0, 1});
    QCOMPARE(eval(named, pred, dir() / "c.lst").scans, size_t(2));
  }

  void a_datasets_split_naming_a_missing_sequence_is_refused() {
    const fs::path truth = dir() / "d" / "truth", pred = dir() / "d" / "pred";
    write_grids(truth / "00000", {0, 1});
    write_grids(pred / "00000", {0, 1});
    test::write_bytes(dir() / "d.lst", split_lines("00000", {0, 1}) + split_lines("00001", {4}));
    EvalOptions o;
    o.split = dir() / "d.lst";
    WILDOCC_EXPECT_DATA_ERROR(evaluate_dataset(truth, pred, o, Ontology::default_ontology(), quiet_),
                              "names sequence 00001");
    o.allow_missing = true;
    const DatasetEvalResult r = evaluate_dataset(truth, pred, o, Ontology::default_ontology(), quiet_);
    QCOMPARE(r.overall.scans, size_t(2));
    QCOMPARE(r.overall.split_frames_missing, size_t(1));
  }
};

QTEST_GUILESS_MAIN(TestEvalSplit)
#include "test_eval_split.moc"
