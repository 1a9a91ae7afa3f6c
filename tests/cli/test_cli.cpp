// The wildocc CLI as a user runs it: help, exit codes, and clear errors.
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QtTest/QtTest>

#include <signal.h>

#include "core/common/folder_lock.h"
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

  // `wildocc eval` and the numpy reference scorer (tests/bench/eval_numpy.py,
  // SPEC §6) give the same geometry IoU and mIoU on the same folders.
  void eval_agrees_with_the_numpy_reference() {
    const std::string python = test::python_with_numpy();
    if (python.empty()) QFAIL("python3 with numpy is missing (packaging/debian-packages.txt lists python3-numpy)");
    const QString world = QString::fromStdString(path("evalworld").string());
    QCOMPARE(run({"synth", "-q", "--out", world, "--scans", "3", "--columns", "512", "--image-every", "0", "--no-truth"}).code, 0);
    const QString a = QString::fromStdString(path("eval-a").string()), b = QString::fromStdString(path("eval-b").string());
    QCOMPARE(run({"generate", "-q", world + "/00000", "--out", a, "--depth-ground", "6", "--depth-non-ground", "7"}).code, 0);
    QCOMPARE(run({"generate", "-q", world + "/00000", "--out", b, "--depth-ground", "6", "--depth-non-ground", "6", "--k", "3"}).code, 0);
    const fs::path json = path("eval-ab.json");
    QCOMPARE(run({"eval", "-q", "--gt", a, "--pred", b, "--json", QString::fromStdString(json.string())}).code, 0);
    const QJsonObject ours = QJsonDocument::fromJson(QByteArray::fromStdString(test::read_bytes(json))).object();
    QProcess reference;
    reference.start(QString::fromStdString(python),
                    {QString::fromStdString((fs::path(WILDOCC_SOURCE_DIR) / "tests/bench/eval_numpy.py").string()), a, b});
    QVERIFY(reference.waitForFinished(-1));
    const QStringList words = QString::fromUtf8(reference.readAllStandardOutput()).split(' ', Qt::SkipEmptyParts);
    QVERIFY2(reference.exitCode() == 0 && words.size() == 6, qPrintable(reference.readAllStandardError()));
    QCOMPARE(words[1].toInt(), 3);
    const double geometry = ours["geometry_iou"].toDouble() * 100, miou = ours["miou"].toDouble() * 100;
    qInfo("wildocc eval %.4f / %.4f, numpy %s / %s", geometry, miou, qPrintable(words[3]), qPrintable(words[5]));
    QVERIFY(geometry > 50 && geometry < 100);  // the two configs differ: the check is not of identical folders
    QVERIFY(std::abs(geometry - words[3].toDouble()) < 1e-3);
    QVERIFY(std::abs(miou - words[5].toDouble()) < 1e-3);
  }

  // The default Poisson resolution is by cell size; a depth given on the
  // command line is the depth used, unless its cell is given too.
  void a_depth_on_the_command_line_replaces_the_default_cell() {
    const QString world = QString::fromStdString(path("depthworld").string());
    QCOMPARE(run({"synth", "-q", "--out", world, "--scans", "2", "--columns", "512", "--image-every", "0", "--no-truth"}).code, 0);
    const auto config_of = [&](const QString& name, const QStringList& flags) {
      const QString out = QString::fromStdString(path(name.toStdString()).string());
      const Result r = run(QStringList{"generate", "-q", world + "/00000", "--out", out} + flags);
      if (r.code != 0) qWarning("%s", qPrintable(r.output));
      return QJsonDocument::fromJson(QByteArray::fromStdString(test::read_bytes(path(name.toStdString()) / "manifest.json")))
          .object()["config"].toObject();
    };
    const QJsonObject by_size = config_of("by-size", {});
    QCOMPARE(by_size["cell_ground"].toDouble(), 0.15);
    QCOMPARE(by_size["cell_non_ground"].toDouble(), 0.08);
    QCOMPARE(by_size["cell_own_mesh"].toDouble(), 0.12);
    const QJsonObject depths = config_of("depths", {"--depth-ground", "6", "--depth-non-ground", "7"});
    QCOMPARE(depths["depth_ground"].toInt(), 6);
    QVERIFY(!depths.contains("cell_ground") && !depths.contains("cell_non_ground") && !depths.contains("cell_own_mesh"));
    const QJsonObject both = config_of("both", {"--depth-ground", "6", "--cell-ground", "0.5"});
    QCOMPARE(both["cell_ground"].toDouble(), 0.5);
    QCOMPARE(both["cell_non_ground"].toDouble(), 0.08);
  }

  // Start-up: wildocc itself loads neither LibTorch (its OFFOcc subcommands
  // run in the wildocc-offocc helper) nor OpenCV's imgcodecs (README, Start-up),
  // nor Open3D, PCL or VTK (the Poisson plugin is loaded by generate alone).
  void the_cli_loads_neither_libtorch_nor_imgcodecs() {
    QProcess readelf;
    readelf.start("readelf", {"--dynamic", qEnvironmentVariable("WILDOCC_CLI")});
    QVERIFY2(readelf.waitForFinished(-1) && readelf.exitCode() == 0, "readelf (binutils) failed");
    const QString needed = QString::fromUtf8(readelf.readAllStandardOutput());
    QVERIFY2(needed.contains("(NEEDED)"), qPrintable(needed));
    for (const char* heavy : {"libtorch", "libc10", "libopencv", "libOpen3D", "libpcl", "libvtk"})
      QVERIFY2(!needed.contains(heavy), qPrintable(QString("wildocc links ") + heavy + ":\n" + needed));
    const Result help = run({"--help"});
    QVERIFY2(help.code == 0 && help.output.contains("train") && help.output.contains("ablate"), qPrintable(help.output));
    const Result train_help = run({"--threads", "1", "train", "--help"});  // handed to the helper, global option first
    QVERIFY2(train_help.code == 0 && train_help.output.contains("Usage: wildocc train"), qPrintable(train_help.output));
  }

  // train's depth-bin overrides pass the checkpoint's own checks before any data is read.
  void train_refuses_depth_bins_a_checkpoint_would_refuse() {
    const Result r = run({"train", "--train", "nowhere/00000:nowhere_gt", "--modality", "camera", "--out",
                          QString::fromStdString(path("bins").string()), "--depth-max", "1.5"});
    QVERIFY2(r.code != 0 && r.output.contains("depth_min < depth_max"), qPrintable(r.output));
    QVERIFY(!fs::exists(path("bins")));
  }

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

    // --causes: every wrong voxel of the confusion matrix gets exactly one cause.
    r = run({"eval", "-q", "--causes", "--gt", out + "/00000/wildocc_truth", "--pred", generated, "--json",
             QString::fromStdString(path("causes.json").string())});
    QCOMPARE(r.code, 0);
    QVERIFY(r.output.contains("wrong voxels by cause") && r.output.contains("unobservable"));
    QFile json_file(QString::fromStdString(path("causes.json").string()));
    QVERIFY(json_file.open(QIODevice::ReadOnly));
    const QJsonObject json = QJsonDocument::fromJson(json_file.readAll()).object();
    const QJsonArray confusion = json["confusion"].toArray();
    double off_diagonal = 0, by_cause = 0;
    for (int t = 0; t < confusion.size(); ++t)
      for (int p = 0; p < confusion[t].toArray().size(); ++p)
        if (t != p) off_diagonal += confusion[t].toArray()[p].toDouble();
    for (const QJsonValue v : json["causes"].toObject()["by_cause"].toObject()) by_cause += v.toDouble();
    QVERIFY(off_diagonal > 0);
    QCOMPARE(json["causes"].toObject()["wrong_voxels"].toDouble(), off_diagonal);
    QCOMPARE(by_cause, off_diagonal);
    // Generated grids carry no mask_lidar: the causes need the synthetic truth.
    r = run({"eval", "-q", "--causes", "--gt", generated, "--pred", generated});
    QCOMPARE(r.code, 1);
    QVERIFY2(r.output.contains("has no mask_lidar"), qPrintable(r.output));
  }

  // A refusal is one "error: FILE: PROBLEM" line: no PCL parser chatter, no
  // LibTorch backtrace (issue 12).
  void refusals_are_one_line() {
    test::write_small_sequence(path("one"), 1);
    const QString seq = QString::fromStdString(path("one").string());
    test::write_bytes(path("bad.ply"), "ply\nformat binary_little_endian 1.0\nelement vertex 5\nproperty float x\nend_header\n12");
    test::write_bytes(path("bad.pcd"), "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 9\nHEIGHT 1\nPOINTS 9\nDATA binary\n1");
    test::write_bytes(path("garbage.pt"), std::string(300, 'x'));
    test::write_bytes(path("ckpt/checkpoint.json"), R"({"config": {}, "modality": "lidar", "epoch": 1})");
    test::write_bytes(path("ckpt/model.pt"), std::string(300, 'x'));
    const QStringList cases[] = {
        {"convert", QString::fromStdString(path("bad.ply").string()), QString::fromStdString(path("x.pcd").string())},
        {"convert", QString::fromStdString(path("bad.pcd").string()), QString::fromStdString(path("x.ply").string())},
        {"infer", "--torchscript", QString::fromStdString(path("garbage.pt").string()), seq, "--out",
         QString::fromStdString(path("pred").string()), "--quiet"},
        {"infer", QString::fromStdString(path("ckpt").string()), seq, "--out", QString::fromStdString(path("pred").string()),
         "--quiet"},
    };
    for (const QStringList& args : cases) {
      const Result r = run(args);
      const QStringList lines = r.output.trimmed().split('\n');
      QVERIFY2(r.code == 1 && lines.size() == 1 && lines[0].startsWith("error: "), qPrintable(args.join(' ') + " →\n" + r.output));
    }
  }

  void a_second_generate_on_one_folder_is_told_who_holds_it() {
    const QString world = QString::fromStdString(path("lockworld").string());
    QCOMPARE(run({"synth", "-q", "--out", world, "--scans", "3", "--columns", "512", "--image-size", "160x100"}).code, 0);
    const QString out = QString::fromStdString(path("lockout").string());
    const QStringList generate = {"generate", "-q", world + "/00000", "--out", out, "--depth-ground", "6", "--depth-non-ground", "7"};
    QProcess first;
    first.setProcessChannelMode(QProcess::MergedChannels);
    first.start(qEnvironmentVariable("WILDOCC_CLI"), generate);
    QVERIFY(first.waitForStarted(-1));
    // Frozen while it holds the lock, so it cannot finish before the second starts;
    // not before it has written its name into the lock (under load that takes a while).
    const auto named = [&] {
      const auto holder = FolderLock::holder_of(out.toStdString());
      return holder && holder->pid == first.processId();
    };
    while (!named()) QVERIFY(!first.waitForFinished(5));
    ::kill(static_cast<pid_t>(first.processId()), SIGSTOP);
    const Result second = run(generate);
    QCOMPARE(second.code, 1);
    QVERIFY2(second.output.contains("in use by wildocc generate (pid " + QString::number(first.processId()) + " on "),
             qPrintable(second.output));
    // Nor may convert write into it (issue 12: it took no lock).
    fs::create_directories(path("grids"));
    write_npy(path("grids/000000.npy"), make_npy("<i8", {1, 4}, std::vector<int64_t>{1, 2, 3, 1}));
    const Result convert = run({"convert", QString::fromStdString(path("grids").string()), out, "--from", "wildocc", "--to", "occ3d"});
    QVERIFY2(convert.code == 1 && convert.output.contains("in use by wildocc generate"), qPrintable(convert.output));
    QVERIFY(!fs::exists(fs::path(out.toStdString()) / "000000.npz"));
    // Killed while holding it: the stale lock is taken over and the run completes.
    ::kill(static_cast<pid_t>(first.processId()), SIGKILL);
    QVERIFY(first.waitForFinished(-1));
    const Result third = run(generate);
    QVERIFY2(third.code == 0 && third.output.contains("3 scans written"), qPrintable(third.output));
  }

  void convert_on_a_full_disk_keeps_the_previous_file() {
    test::write_small_sequence(path("fullseq"), 1);
    write_npy(path("rows.npy"), make_npy("<i8", {2, 4}, std::vector<int64_t>{1, 2, 3, 1, 4, 5, 6, 2}));
    const QString target = QString::fromStdString(path("out.npz").string());
    QCOMPARE(run({"convert", QString::fromStdString(path("rows.npy").string()), target}).code, 0);
    const std::string before = test::read_bytes(path("out.npz"));
    write_npy(path("rows.npy"), make_npy("<i8", {1, 4}, std::vector<int64_t>{7, 7, 7, 3}));
    qputenv("WILDOCC_FAIL_WRITES", "out.npz");
    const Result r = run({"convert", QString::fromStdString(path("rows.npy").string()), target});
    qunsetenv("WILDOCC_FAIL_WRITES");
    QVERIFY2(r.code == 1 && r.output.contains("No space left on device"), qPrintable(r.output));
    QCOMPARE(test::read_bytes(path("out.npz")), before);
    for (const auto& entry : fs::directory_iterator(path("")))
      QVERIFY2(entry.path().filename().string().find(".tmp-") == std::string::npos, entry.path().c_str());
  }

  // `ablate --rows M` trains M and the rows it starts from (L_t, C_td), no
  // other, and prints M against L beside the baselines.
  void ablate_trains_the_rows_asked_for_and_the_rows_they_need() {
    const QString world = QString::fromStdString(path("ablworld").string());
    QCOMPARE(run({"synth", "-q", "--out", world, "--scans", "4", "--columns", "512", "--image-size", "160x96"}).code, 0);
    const QString seq = world + "/00000", gt = QString::fromStdString(path("ablgt").string());
    QCOMPARE(run({"generate", "-q", seq, "--out", gt, "--depth-ground", "6", "--depth-non-ground", "7"}).code, 0);
    const fs::path out = path("abl");
    const Result r = run({"ablate", "--config", "tiny", "--train", seq + ":" + gt, "--val", seq + ":" + gt, "--epochs", "1",
                          "--max-train-scans", "1", "--max-val-scans", "1", "--threads", "2", "--quiet", "--rows", "M",
                          "--out", QString::fromStdString(out.string())});
    QVERIFY2(r.code == 0, qPrintable(r.output));
    for (const char* trained : {"L_t", "C_td", "M"}) QVERIFY2(fs::exists(out / trained / "checkpoint.json"), trained);
    for (const char* skipped : {"L_nt", "C_t", "C_td_np"}) QVERIFY2(!fs::exists(out / skipped), skipped);
    QVERIFY2(r.output.contains("ego prior (no sensor)") && r.output.contains("M, from L and C (t + d) vs L, temporal: mIoU"),
             qPrintable(r.output));
    const Result bad = run({"ablate", "--train", seq + ":" + gt, "--val", seq + ":" + gt, "--rows", "L_t,Q",
                            "--out", QString::fromStdString(path("abl-bad").string())});
    QVERIFY2(bad.code != 0 && bad.output.contains("Q") && !fs::exists(path("abl-bad")), qPrintable(bad.output));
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
