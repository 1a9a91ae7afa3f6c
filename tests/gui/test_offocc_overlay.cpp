// OFFOcc in the studio: a prediction against the ground truth (true positive,
// false negative, false positive, wrong class), the per-class IoU table and
// its highlight, a screenshot of the overlay against a reference, and
// "Run OFFOcc" with a checkpoint trained here, in the background.
#include <QtTest/QtTest>

#include <QSettings>
#include <QStandardPaths>
#include <QTableWidget>

#include "app/studio/main_window.h"
#include "core/common/progress.h"
#include "core/formats/occupancy_io.h"
#include "core/metrics/confusion.h"
#include "core/metrics/grid_diff.h"
#include "core/ontology/ontology.h"
#include "core/pipeline/generate.h"
#include "core/rellis/sequence.h"
#include "core/synth/synth_sequence.h"
#include "tests/gui/screenshot_compare.h"
#include "tests/support/test_support.h"
#include "widgets/jobs/background_job.h"
#include "widgets/views/opengl_setup.h"
#include "widgets/views/scene_view.h"
#ifdef WILDOCC_HAVE_TORCH
#include "core/offocc/offocc_engine.h"
#endif

using namespace wildocc;
namespace fs = std::filesystem;

class TestOffoccOverlay : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;
  QString sequence_;

 private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);
    QSettings().clear();
    sequence_ = QString::fromStdString(test::synthesize_plot(tmp_.path().toStdString(), 4, 240, 150).string());
  }

  void shows_a_prediction_against_the_truth_with_its_iou() {
    MainWindow window;
    window.resize(1280, 800);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QVERIFY(!window.open_sequence(sequence_, false));
    const GridSpec spec = GridSpec::paper_default();
    const OccupancyGrid truth = read_occupancy(synth::truth_path(sequence_.toStdString(), 0), OccupancyFormat::Occ3D, spec,
                                               Ontology::default_ontology());
    // A prediction with known mistakes: every 5th occupied voxel missed, every 7th relabelled,
    // and the layer above the top occupied voxel of every 9th column added.
    OccupancyGrid prediction = truth;
    size_t n = 0, missed = 0, relabelled = 0, added = 0;
    for (size_t v = 0; v < truth.size(); ++v) {
      const uint8_t l = truth.labels()[v];
      if (l == kEmpty || l == kIgnore) continue;
      if (++n % 5 == 0) prediction.labels()[v] = kEmpty, ++missed;
      else if (n % 7 == 0) prediction.labels()[v] = static_cast<uint8_t>(l % 8 + 1), ++relabelled;
    }
    for (int i = 0; i < spec.dims[0]; i += 3)
      for (int j = 0; j < spec.dims[1]; j += 3)
        if (truth.at(i, j, 39) == kEmpty && truth.at(i, j, 38) == kEmpty) prediction.set(i, j, 39, 1), ++added;
    window.set_prediction(0, prediction);
    QCOMPARE(window.voxel_source(), VoxelSource::PredictionDiff);
    const OccupancyGrid& shown = *window.shown_grid();
    const auto count = [&](uint8_t kind) { return static_cast<size_t>(std::count(shown.labels().begin(), shown.labels().end(), kind)); };
    QCOMPARE(count(kDiffMissing), missed);
    QCOMPARE(count(kDiffOtherClass), relabelled);
    QCOMPARE(count(kDiffExtra), added);
    // Geometry IoU: occupied in both / occupied in either.
    const double both = static_cast<double>(n - missed), either = static_cast<double>(n + added);
    QVERIFY(std::abs(window.prediction_iou(0, false) - 100 * both / either) < 1e-9);
    QCOMPARE(window.iou_table()->item(0, 0)->text(), QString::number(100 * both / either, 'f', 1));
    QCOMPARE(window.iou_table()->item(0, 1)->text(), window.iou_table()->item(0, 0)->text());  // one scan run so far
    test::compare_with_reference(window.scene_view()->grab_frame(), "studio-prediction-overlay");
    // A click on grass's row shows only voxels where truth or prediction is grass.
    const size_t all_faces = window.scene_view()->voxel_face_count();
    window.iou_table()->cellClicked(1, 0);
    const size_t grass_faces = window.scene_view()->voxel_face_count();
    QVERIFY(grass_faces > 0 && grass_faces < all_faces);
    window.iou_table()->cellClicked(1, 0);  // a second click clears it
    QCOMPARE(window.scene_view()->voxel_face_count(), all_faces);

    // The run's column sums the scans run; a scan run again replaces its counts.
    const OccupancyGrid truth1 = read_occupancy(synth::truth_path(sequence_.toStdString(), 1), OccupancyFormat::Occ3D,
                                                spec, Ontology::default_ontology());
    OccupancyGrid off1 = truth1;
    for (size_t v = 0; v < off1.size(); v += 3) off1.labels()[v] = off1.labels()[v] == kEmpty ? 2 : kEmpty;
    window.set_prediction(1, off1);
    ConfusionMatrix expected;
    expected.add(truth, prediction);
    expected.add(truth1, off1);
    QVERIFY(std::abs(window.prediction_iou(0, true) - 100 * expected.geometry_iou()) < 1e-9);
    QVERIFY(std::abs(window.prediction_iou(3, true) - 100 * expected.class_iou(3)) < 1e-9);
    QVERIFY(std::abs(window.prediction_iou(0, false) - 100 * both / either) < 1e-9);  // still scan 0's own
    window.set_prediction(0, truth);
    ConfusionMatrix replaced;
    replaced.add(truth, truth);
    replaced.add(truth1, off1);
    QVERIFY(std::abs(window.prediction_iou(0, true) - 100 * replaced.geometry_iou()) < 1e-9);
    QCOMPARE(window.prediction_iou(0, false), 100.0);
  }

  void runs_offocc_on_the_current_scan_in_the_background() {
#ifndef WILDOCC_HAVE_TORCH
    QSKIP("built without LibTorch");
#else
    const fs::path labels = fs::path(tmp_.path().toStdString()) / "generated";
    SilentProgress quiet;
    GtConfig gt = GtConfig::paper_depths();
    gt.depth_ground = 7;
    gt.depth_non_ground = 8;
    generate_ground_truth(Sequence::open(sequence_.toStdString()), labels, gt, quiet);
    TrainOptions o;
    o.config = OffoccConfig::tiny();
    o.config.epochs = 1;
    o.config.batch = 2;
    o.config.temporal = false;
    o.train = {DataSource{sequence_.toStdString(), labels, std::nullopt}};
    o.out = fs::path(tmp_.path().toStdString()) / "ckpt";
    o.threads = 2;
    train_offocc(o, quiet);

    MainWindow window;
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QVERIFY(!window.open_sequence(sequence_, false));
    QVERIFY(!window.run_offocc());  // no checkpoint chosen yet
    window.set_offocc_checkpoint(QString::fromStdString(o.out.string()));
    window.show_scan(2);
    QVERIFY(window.run_offocc());
    QVERIFY(window.job().running());
    window.job().wait();
    QVERIFY(window.has_prediction(2));
    QCOMPARE(window.voxel_source(), VoxelSource::PredictionDiff);
    QVERIFY(!std::isnan(window.prediction_iou(0, true)));
    window.set_voxel_source(VoxelSource::Prediction);
    QVERIFY(window.shown_grid() != nullptr);
#endif
  }
};

int main(int argc, char** argv) {
  wildocc::configure_opengl_surface();
  QApplication app(argc, argv);
  TestOffoccOverlay test;
  return QTest::qExec(&test, argc, argv);
}
#include "test_offocc_overlay.moc"
