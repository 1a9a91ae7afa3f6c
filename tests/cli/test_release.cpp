// The whole release, end to end through the CLI as a user runs it: a root
// laid out as the zips unpack (synth --layout release), info / generate /
// eval / convert on the root and its split lists, the published labels.
#include <QtTest/QtTest>

#include <nlohmann/json.hpp>

#include "core/common/atomic_file.h"
#include "core/rellis/dataset.h"
#include "core/rellis/layout.h"
#include "tests/support/test_support.h"

using namespace wildocc;
namespace fs = std::filesystem;

class TestRelease : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;
  fs::path out_, root_, generated_;

  using Result = test::ProcessResult;
  static Result run(const QStringList& args) { return test::run_cli(args); }
  static QString q(const fs::path& p) { return QString::fromStdString(p.string()); }
  static std::set<std::string> npy_stems(const fs::path& dir) {
    std::set<std::string> stems;
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().extension() == ".npy") stems.insert(e.path().stem().string());
    return stems;
  }

 private slots:
  void initTestCase() {
    QVERIFY2(!qEnvironmentVariable("WILDOCC_CLI").isEmpty(), "WILDOCC_CLI is not set");
    out_ = fs::path(tmp_.path().toStdString()) / "download";
    const Result r = run({"synth", "--layout", "release", "--sequences", "2", "--scans", "12", "--columns", "1024",
                          "--image-size", "96x60", "--out", q(out_), "-q"});
    QVERIFY2(r.code == 0, qPrintable(r.output));
    root_ = out_ / "Rellis-3D";
    generated_ = fs::path(tmp_.path().toStdString()) / "generated";
  }

  void info_of_the_root_lists_every_sequence_with_its_calibration_source() {
    const Result r = run({"info", "-q", q(root_)});
    QVERIFY2(r.code == 0, qPrintable(r.output));
    QVERIFY(r.output.contains(QRegularExpression("00000 +12 .* yes .*Rellis_3D/ +0")));
    QVERIFY(r.output.contains(QRegularExpression("00001 +12 .*Rellis_3D/ +0")));
    QVERIFY(r.output.contains(QRegularExpression("total +24 ")));
    const Result one = run({"info", "-q", q(root_ / "00001")});
    QVERIFY2(one.code == 0, qPrintable(one.output));
    QVERIFY(one.output.contains("camera→os1  " + q(out_ / "Rellis_3D/00001/transforms.yaml")));
    QVERIFY(one.output.contains("0 problems"));
  }

  void info_names_missing_extrinsics_and_exits_non_zero() {
    const fs::path copy = fs::path(tmp_.path().toStdString()) / "no-cam2lidar";
    fs::create_directories(copy);
    fs::copy(root_, copy / "Rellis-3D", fs::copy_options::recursive);  // without the Rellis_3D root
    const Result r = run({"info", "-q", q(copy / "Rellis-3D/00000")});
    QCOMPARE(r.code, 1);
    QVERIFY(r.output.contains("camera→os1  MISSING"));
    QVERIFY(r.output.contains("transforms.yaml not found"));
    QVERIFY(r.output.contains("camera overlay and OFFOcc's camera and fusion branches disabled"));
    const Result root = run({"info", "-q", q(copy / "Rellis-3D")});
    QCOMPARE(root.code, 1);
    QVERIFY(root.output.contains(QRegularExpression("00001 +12 .*MISSING")));
    // --calib-root points at the extrinsics wherever the user unpacked them.
    const Result found = run({"info", "-q", q(copy / "Rellis-3D/00000"), "--calib-root", q(out_ / "Rellis_3D")});
    QVERIFY2(found.code == 0, qPrintable(found.output));
  }

  void generate_of_a_split_writes_exactly_its_scans() {
    const Result r = run({"generate", q(root_) + "@pt_test.lst", "--out", q(generated_), "-q"});
    QVERIFY2(r.code == 0, qPrintable(r.output));
    const SplitFrames split = read_split_list(root_ / "pt_test.lst");
    QCOMPARE(split.size(), size_t(2));
    for (const auto& [name, frames] : split) {
      std::set<std::string> expected;
      for (uint32_t f : frames) expected.insert(layout::frame_name(f));
      QCOMPARE(npy_stems(generated_ / name), expected);
    }
    const auto manifest = nlohmann::json::parse(read_file(generated_ / "manifest.json"));
    QCOMPARE(manifest.at("sequences").size(), size_t(2));
    QCOMPARE(manifest.at("sequences")[1].at("name").get<std::string>(), std::string("00001"));
    QCOMPARE(manifest.at("sequences")[1].at("scans_written").get<size_t>(), split.at("00001").size());
  }

  // Issue 12: on a root, --no-overwrite used to refuse only on reaching the
  // sequence of another config, after the ones before it were generated.
  void no_overwrite_on_a_root_refuses_before_any_sequence_is_generated() {
    const fs::path out = fs::path(tmp_.path().toStdString()) / "second-config";
    fs::create_directories(out);
    fs::copy(generated_ / "00001", out / "00001", fs::copy_options::recursive);  // the default config's
    const Result r =
        run({"generate", q(root_) + "@pt_test.lst", "--out", q(out), "--k", "7", "--no-overwrite", "-q"});
    QCOMPARE(r.code, 1);
    QVERIFY2(r.output.contains("2 scans were generated with another config"), qPrintable(r.output));
    QVERIFY2(!fs::exists(out / "00000"), "00000 was generated before 00001 was refused");
    for (const std::string& stem : npy_stems(out / "00001"))
      QCOMPARE(read_file(out / "00001" / (stem + ".npy")), read_file(generated_ / "00001" / (stem + ".npy")));
  }

  void generate_of_a_sequence_split_keeps_the_old_forms() {
    const fs::path out = fs::path(tmp_.path().toStdString()) / "one";
    const Result r = run({"generate", q(root_ / "00001") + "@val", "--out", q(out), "-q"});
    QVERIFY2(r.code == 0, qPrintable(r.output));
    QCOMPARE(npy_stems(out), (std::set<std::string>{"000009"}));
  }

  void eval_pairs_sequences_and_frames() {
    const Result r = run({"eval", "--gt", q(root_), "--pred", q(generated_), "--split", q(root_ / "pt_test.lst"),
                          "--mask", "mask_lidar", "-q"});
    QVERIFY2(r.code == 0, qPrintable(r.output));
    QVERIFY(r.output.contains(QRegularExpression("00000 +2 +\\d+ +\\d+\\.\\d\\d")));
    QVERIFY(r.output.contains(QRegularExpression("00001 +2 +\\d+ +\\d+\\.\\d\\d")));
    QVERIFY(r.output.contains("overall: 4 scans"));
    // A sequence missing on one side is named.
    const fs::path partial = fs::path(tmp_.path().toStdString()) / "partial";
    fs::create_directories(partial);
    fs::copy(generated_ / "00000", partial / "00000", fs::copy_options::recursive);
    const Result missing = run({"eval", "--gt", q(generated_), "--pred", q(partial), "-q"});
    QCOMPARE(missing.code, 1);
    QVERIFY2(missing.output.contains("no prediction for sequence 00001"), qPrintable(missing.output));
  }

  void published_labels_score_100_against_ours() {
    const fs::path published = fs::path(tmp_.path().toStdString()) / "published";
    const Result c = run({"convert", q(generated_), q(published), "--to", "wildocc-v1", "-q"});
    QVERIFY2(c.code == 0, qPrintable(c.output));
    QVERIFY(read_file(published / "00000/grid.yaml").find("format: wildocc-v1") != std::string::npos);
    const Result r = run({"eval", "--gt", q(published), "--pred", q(generated_), "-q"});
    QVERIFY2(r.code == 0, qPrintable(r.output));
    QVERIFY(r.output.contains("geometry IoU  100.00"));
    QVERIFY(r.output.contains("mIoU          100.00"));
    // Without the folder's marker the format is a flag; read as ours it is refused with the hint.
    fs::remove(published / "00000/grid.yaml");
    const Result unmarked = run({"eval", "--gt", q(published / "00000"), "--pred", q(generated_ / "00000"), "-q"});
    QCOMPARE(unmarked.code, 1);  // bush is raw 19, no occupancy id
    QVERIFY2(unmarked.output.contains("a published WildOcc label file reads as format wildocc-v1"), qPrintable(unmarked.output));
    const Result flagged =
        run({"eval", "--gt", q(published / "00000"), "--gt-format", "wildocc-v1", "--pred", q(generated_ / "00000"), "-q"});
    QVERIFY2(flagged.code == 0 && flagged.output.contains("geometry IoU  100.00"), qPrintable(flagged.output));
    // And back: the published layout converted to ours is our grid, byte for byte.
    const fs::path back = fs::path(tmp_.path().toStdString()) / "back";
    QCOMPARE(run({"convert", q(published / "00001"), q(back), "--to", "wildocc", "-q"}).code, 0);
    for (const std::string& stem : npy_stems(generated_ / "00001"))
      QCOMPARE(read_file(back / (stem + ".npy")), read_file(generated_ / "00001" / (stem + ".npy")));
  }

  void grid_presets_are_accepted_by_every_command_that_takes_a_grid() {
    const Result r = run({"eval", "--gt", q(generated_), "--pred", q(generated_), "--grid", "paper", "-q"});
    QVERIFY2(r.code == 0, qPrintable(r.output));
    const Result bad = run({"eval", "--gt", q(generated_), "--pred", q(generated_), "--grid", "wildocc-v9", "-q"});
    QCOMPARE(bad.code, 1);
    QVERIFY(bad.output.contains("neither a preset"));
  }
};

QTEST_GUILESS_MAIN(TestRelease)
#include "test_release.moc"
