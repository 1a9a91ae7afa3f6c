// The studio and wildocc-render on a download laid out as the release's zips
// unpack: help with no display, a dataset root with its sequence chooser, and
// the published labels (wildocc-v1) drawn exactly as our own format.
#include <QtTest/QtTest>

#include "app/studio/main_window.h"
#include "app/studio/screenshot.h"
#include "core/common/progress.h"
#include "core/formats/occupancy_convert.h"
#include "core/ontology/ontology.h"
#include "core/pipeline/generate_dataset.h"
#include "core/rellis/dataset.h"
#include "core/rellis/layout.h"
#include "tests/support/test_support.h"

using namespace wildocc;
namespace fs = std::filesystem;

namespace {
using Run = test::ProcessResult;
// A child with no display at all: DISPLAY removed, no platform forced.
Run run_without_display(const QString& program, const QStringList& args) {
  return test::run_process(program, args, {"DISPLAY", "WAYLAND_DISPLAY", "QT_QPA_PLATFORM"});
}
Run run(const QString& program, const QStringList& args) { return test::run_process(program, args); }

QString q(const fs::path& p) { return QString::fromStdString(p.string()); }
}  // namespace

class TestReleaseStudio : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;
  fs::path root_, generated_, published_;

 private slots:
  void initTestCase() {
    root_ = test::synthesize_release(fs::path(tmp_.path().toStdString()) / "download", 2, 6, 160, 100);
    generated_ = fs::path(tmp_.path().toStdString()) / "generated";
    published_ = fs::path(tmp_.path().toStdString()) / "published";
    SilentProgress quiet;
    generate_dataset(select_dataset(root_.string() + "@pt_test.lst"), generated_, GtConfig{}, Ontology::default_ontology(), quiet);
    OccupancyConversion to_v1;
    to_v1.to = OccupancyFormat::WildOccV1;
    QVERIFY(convert_occupancy(generated_, published_, to_v1, Ontology::default_ontology(), quiet) > 0);
  }

  void help_and_version_print_with_no_display() {
    for (const QString& flag : {"--help", "-h"}) {
      const Run r = run_without_display(WILDOCC_STUDIO, {flag});
      QVERIFY2(r.code == 0, qPrintable(r.output));
      QVERIFY(r.output.contains("Usage:"));
      QVERIFY(r.output.contains("--labels-format"));
    }
    const Run version = run_without_display(WILDOCC_STUDIO, {"--version"});
    QVERIFY2(version.code == 0 && version.output.contains("WildOcc Studio 0."), qPrintable(version.output));
    const Run render = run_without_display(WILDOCC_RENDER, {"--help"});
    QVERIFY2(render.code == 0 && render.output.contains("--labels-format"), qPrintable(render.output));
  }

  // Start-up (docs/studio.md): the studio links neither LibTorch (OFFOcc runs
  // in its plugin) nor Open3D or PCL (the Poisson plugin), whose loading took
  // 0.55 s of every start before its first line of main.
  void the_studio_links_neither_libtorch_nor_open3d() {
    const Run readelf = run("readelf", {"--dynamic", WILDOCC_STUDIO});
    QVERIFY2(readelf.code == 0 && readelf.output.contains("(NEEDED)"), qPrintable(readelf.output));
    for (const char* heavy : {"libtorch", "libc10", "libOpen3D", "libpcl"})
      QVERIFY2(!readelf.output.contains(heavy), qPrintable(QString("wildocc-studio links ") + heavy + ":\n" + readelf.output));
  }

  void opens_a_root_with_a_sequence_chooser_and_labels_that_follow() {
    MainWindow window;
    QVERIFY(!window.open_sequence(q(root_) + "@pt_test.lst", false));
    QCOMPARE(window.dataset_sequences(), (QStringList{"00000", "00001"}));
    QCOMPARE(window.sequence()->name(), std::string("00000"));
    // The split's first scan is shown (6 scans: train 0-3, val 4, test 5).
    QCOMPARE(window.sequence()->frame(static_cast<size_t>(window.current_scan())), 5u);
    QVERIFY(!window.open_labels(q(generated_), false));
    QCOMPARE(window.voxel_source(), VoxelSource::Labels);
    QVERIFY(window.shown_grid());
    const OccupancyGrid first = *window.shown_grid();
    QVERIFY(!window.switch_sequence(1, false));
    QCOMPARE(window.sequence()->name(), std::string("00001"));
    QCOMPARE(window.sequence()->frame(static_cast<size_t>(window.current_scan())), 5u);
    QVERIFY(window.shown_grid());
    const OccupancyGrid expected = read_occupancy(generated_ / "00001/000005.npy", OccupancyFormat::WildOcc,
                                                  GridSpec::paper_default(), Ontology::default_ontology());
    QCOMPARE(*window.shown_grid(), expected);
    QVERIFY(!(first == expected));  // the other sequence's labels, not the first's
  }

  void the_published_labels_look_exactly_like_ours_in_the_studio() {
    QStringList shots;
    for (const fs::path& labels : {generated_, published_}) {
      const QString out = tmp_.path() + "/studio-" + q(labels.filename()) + ".png";
      const Run r = run(WILDOCC_STUDIO, {q(root_), "--sequence", "00001", "--scan", "5", "--labels", q(labels),
                                          "--layer", "labels", "--screenshot", out});
      QVERIFY2(r.code == 0, qPrintable(r.output));
      shots << out;
    }
    const QImage ours(shots[0]), theirs(shots[1]);
    QVERIFY(!ours.isNull());
    if (ours != theirs) {
      theirs.save(tmp_.path() + "/studio-published-actual.png");
      QFAIL("the studio draws the wildocc-v1 labels differently from the same labels in our format");
    }
  }

  void the_published_labels_look_exactly_like_ours_in_wildocc_render() {
    QStringList shots;
    for (const fs::path& labels : {generated_, published_}) {
      const QString out = tmp_.path() + "/render-" + q(labels.filename()) + ".png";
      const Run r = run_without_display(WILDOCC_RENDER, {q(root_), "--sequence", "00001", "--scan", "5", "--layer",
                                                         "labels", "--labels", q(labels), "--size", "640x400", "--out", out});
      QVERIFY2(r.code == 0, qPrintable(r.output));
      shots << out;
    }
    QCOMPARE(QImage(shots[0]), QImage(shots[1]));
    // The flag overrides a folder without its marker.
    fs::remove(published_ / "00001/grid.yaml");
    const QString out = tmp_.path() + "/render-flag.png";
    const Run flagged = run_without_display(WILDOCC_RENDER, {q(root_), "--sequence", "00001", "--scan", "5", "--layer", "labels",
                                                             "--labels", q(published_ / "00001"), "--labels-format",
                                                             "wildocc-v1", "--size", "640x400", "--out", out});
    QVERIFY2(flagged.code == 0, qPrintable(flagged.output));
    QCOMPARE(QImage(out), QImage(shots[0]));
  }
};

QTEST_MAIN(TestReleaseStudio)
#include "test_release_studio.moc"
