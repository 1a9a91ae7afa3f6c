// The wildocc CLI as a user runs it: help, exit codes, and clear errors.
#include <QtTest/QtTest>

#include "core/formats/npy.h"
#include "core/rellis/layout.h"
#include "tests/support/test_support.h"

using namespace wildocc;
namespace fs = std::filesystem;

class TestCli : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;
  fs::path path(const std::string& name) { return fs::path(tmp_.path().toStdString()) / name; }

  using Result = test::ProcessResult;
  static Result run(const QStringList& args) { return test::run_cli(args); }

 private slots:
  void initTestCase() { QVERIFY2(!qEnvironmentVariable("WILDOCC_CLI").isEmpty(), "WILDOCC_CLI is not set"); }

  void every_subcommand_has_help() {
    for (const char* cmd : {"synth", "info", "convert"}) {
      const Result r = run({cmd, "--help"});
      QCOMPARE(r.code, 0);
      QVERIFY(r.output.contains("Usage"));
    }
    QVERIFY(run({}).code != 0);
  }

  void info_summarizes_a_good_sequence_and_exits_zero() {
    test::write_small_sequence(path("good"), 3);
    const Result r = run({"info", "-q", QString::fromStdString(path("good").string())});
    QCOMPARE(r.code, 0);
    QVERIFY(r.output.contains("scans        3"));
    QVERIFY(r.output.contains("bush"));
    QVERIFY(r.output.contains("0 problems"));
  }

  void info_lists_every_problem_and_exits_non_zero() {
    test::write_small_sequence(path("bad"), 3);
    test::write_bytes(path("bad") / layout::kScansDir / "000001.bin", std::string(33, 'x'));
    test::write_bytes(path("bad") / layout::kLabelsDir / "000002.label", std::string(8, '\0'));
    const Result r = run({"info", "-q", QString::fromStdString(path("bad").string())});
    QCOMPARE(r.code, 1);
    QVERIFY(r.output.contains("000001.bin: size 33 bytes is not a multiple of 16"));
    QVERIFY(r.output.contains("000002.label: 2 labels for 96 records"));
    QVERIFY(r.output.contains("2 problems"));
  }

  void bad_input_gives_a_clear_error() {
    Result r = run({"info", QString::fromStdString(path("missing").string())});
    QCOMPARE(r.code, 1);
    QVERIFY(r.output.contains("error: ") && r.output.contains("missing: sequence folder does not exist"));
    write_npy(path("f.npy"), make_npy("<f4", {1, 4}, std::vector<float>(4)));
    r = run({"convert", QString::fromStdString(path("f.npy").string()), QString::fromStdString(path("g.npz").string())});
    QCOMPARE(r.code, 1);
    QVERIFY(r.output.contains("f.npy: dtype is <f4, expected int64"));
    QVERIFY(!fs::exists(path("g.npz")));
  }

  void synth_then_info_then_convert() {
    const QString out = QString::fromStdString(path("world").string());
    Result r = run({"synth", "-q", "--out", out, "--scans", "3", "--columns", "512", "--image-size", "160x100"});
    QCOMPARE(r.code, 0);
    QVERIFY(r.output.contains("scans/s"));
    r = run({"info", "-q", out + "/00000"});
    QCOMPARE(r.code, 0);
    const QString truth = out + "/00000/wildocc_truth/000001.npz";
    r = run({"convert", truth, QString::fromStdString(path("t.npy").string())});
    QCOMPARE(r.code, 0);
    r = run({"convert", QString::fromStdString(path("t.npy").string()), QString::fromStdString(path("t.ply").string())});
    QCOMPARE(r.code, 0);
    QVERIFY(fs::file_size(path("t.ply")) > 1000);
    const QString generated = QString::fromStdString(path("generated").string());
    r = run({"generate", "-q", out + "/00000", "--out", generated, "--depth-ground", "6", "--depth-non-ground", "7"});
    QCOMPARE(r.code, 0);
    QVERIFY(r.output.contains("3 scans written"));
    r = run({"eval", "-q", "--gt", out + "/00000/wildocc_truth", "--pred", generated, "--mask", "mask_lidar", "--json",
             QString::fromStdString(path("eval.json").string())});
    QCOMPARE(r.code, 0);
    QVERIFY(r.output.contains("geometry IoU") && r.output.contains("mIoU"));
    QVERIFY(fs::exists(path("eval.json")));
  }

  void generate_rejects_a_scan_without_a_pose() {
    test::write_small_sequence(path("nopose"), 3);
    test::write_bytes(path("nopose") / "poses.txt", "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 0 0 1 0 0 0 0 1 0\n");
    const Result r = run({"generate", "-q", QString::fromStdString(path("nopose").string()), "--out",
                          QString::fromStdString(path("nopose-out").string())});
    QCOMPARE(r.code, 1);
    QVERIFY(r.output.contains("poses.txt: 2 poses for 3 scans"));
  }
};

QTEST_GUILESS_MAIN(TestCli)
#include "test_cli.moc"
