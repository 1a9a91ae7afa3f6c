// `wildocc eval --plot` and `wildocc bench generate --plot` (issue 42): each
// writes a PNG of the expected size that is not one colour, through the
// wildocc-plot helper; without the helper the CLI says what is missing.
#include <QImage>
#include <QtTest/QtTest>

#include <filesystem>
#include <set>

#include "tests/support/test_support.h"

namespace fs = std::filesystem;
using Result = wildocc::test::ProcessResult;

class TestCliPlots : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;
  QString path(const char* name) const { return tmp_.path() + "/" + name; }
  static Result run(const QStringList& args) { return wildocc::test::run_cli(args); }

  // The distinct colours of an image, on a coarse lattice of its pixels.
  static size_t colours(const QImage& image) {
    std::set<QRgb> seen;
    for (int y = 0; y < image.height(); y += 3)
      for (int x = 0; x < image.width(); x += 3) seen.insert(image.pixel(x, y));
    return seen.size();
  }

 private slots:
  void eval_plot_draws_the_bars_and_the_matrix() {
    const QString world = path("world");
    QCOMPARE(run({"synth", "-q", "--out", world, "--scans", "3", "--columns", "512", "--image-every", "0"}).code, 0);
    QCOMPARE(run({"generate", "-q", world + "/00000", "--out", path("labels"), "--depth-ground", "6", "--depth-non-ground", "7"}).code, 0);
    const QString png = path("eval.png");
    const Result r = run({"eval", "-q", "--gt", world + "/00000/wildocc_truth", "--pred", path("labels"), "--plot", png});
    QVERIFY2(r.code == 0, qPrintable(r.output));
    const QImage image(png);
    QVERIFY(!image.isNull());
    qInfo("eval --plot: %dx%d, %zu colours", image.width(), image.height(), colours(image));
    QVERIFY(image.width() >= 1000 && image.height() >= 400);  // 8 bars beside a 9 x 9 matrix of 44-pixel cells
    QVERIFY(colours(image) > 30);                              // the class colours, the shades, the text
    QVERIFY(!fs::exists((png + ".plot.json").toStdString()));  // its input is gone

    // Without the helper beside the CLI: a clear error, no picture.
    const fs::path alone = fs::path(path("alone").toStdString());
    fs::create_directories(alone);
    fs::copy_file(qEnvironmentVariable("WILDOCC_CLI").toStdString(), alone / "wildocc");
    QProcess cli;
    cli.start(QString::fromStdString((alone / "wildocc").string()),
              {"eval", "-q", "--gt", world + "/00000/wildocc_truth", "--pred", path("labels"), "--plot", path("none.png")});
    QVERIFY(cli.waitForFinished(-1));
    QVERIFY(cli.exitCode() != 0);
    QVERIFY2(QString::fromUtf8(cli.readAllStandardError()).contains("--plot needs"), "no word of the missing helper");
    QVERIFY(!QFile::exists(path("none.png")));
  }

  void bench_generate_plot_draws_the_stage_times() {
    const QString png = path("stages.png");
    const Result r = run({"bench", "generate", "--work", path("bench"), "--scans", "4", "--depth-ground", "6",
                          "--depth-non-ground", "7", "--plot", png});
    QVERIFY2(r.code == 0, qPrintable(r.output));
    const QImage image(png);
    QVERIFY(!image.isNull());
    qInfo("bench generate --plot: %dx%d, %zu colours", image.width(), image.height(), colours(image));
    QVERIFY(image.width() >= 700 && image.height() >= 200);
    QVERIFY(colours(image) > 5);
  }
};

QTEST_GUILESS_MAIN(TestCliPlots)
#include "test_cli_plots.moc"
