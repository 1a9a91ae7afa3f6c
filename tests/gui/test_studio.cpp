// The studio window: opens a synthetic sequence, steps through scans with the
// keyboard, and renders a non-uniform 3D view with the class colours.
#include <QtTest/QtTest>
#include <QListWidget>
#include <QMessageBox>
#include <QTreeWidget>
#include <QSettings>
#include <QStandardPaths>
#include <set>

#include "app/studio/main_window.h"
#include "app/studio/session/studio_session.h"
#include "widgets/views/opengl_setup.h"
#include "core/common/progress.h"
#include "core/ontology/ontology.h"
#include "core/pipeline/generate.h"
#include "core/rellis/layout.h"
#include "core/rellis/sequence.h"
#include "core/synth/synth_sequence.h"
#include "tests/support/test_support.h"
#include "widgets/jobs/background_job.h"
#include "widgets/views/image_view.h"
#include "widgets/views/scene_view.h"

using namespace wildocc;
namespace fs = std::filesystem;

class TestStudio : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;
  QString sequence_, labels_;

 private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);  // settings and cache away from the user's
    QSettings().clear();
    sequence_ = QString::fromStdString(test::synthesize_plot(tmp_.path().toStdString(), 4, 240, 150).string());
    SilentProgress quiet;
    GtConfig gt = GtConfig::paper_depths();
    gt.depth_ground = 7;
    gt.depth_non_ground = 8;
    gt.save_intermediate = true;
    labels_ = tmp_.path() + "/generated";
    generate_ground_truth(Sequence::open(sequence_.toStdString()), labels_.toStdString(), gt, quiet);
  }

  void shows_voxel_layers_and_the_legend_hides_classes() {
    MainWindow window;
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QVERIFY(!window.open_sequence(sequence_, false));
    QCOMPARE(window.voxel_source(), VoxelSource::Truth);
    const size_t truth_faces = window.scene_view()->voxel_face_count();
    QVERIFY(truth_faces > 1000);
    QVERIFY(!window.open_labels(labels_, false));
    QCOMPARE(window.voxel_source(), VoxelSource::Labels);
    const size_t label_faces = window.scene_view()->voxel_face_count();
    QVERIFY(label_faces > 1000 && label_faces != truth_faces);
    QTreeWidgetItem* grass = window.legend()->topLevelItem(0);
    QCOMPARE(grass->text(0), QString("grass"));
    QVERIFY(grass->text(1).toInt() > 100);
    grass->setCheckState(0, Qt::Unchecked);
    QVERIFY(window.scene_view()->voxel_face_count() < label_faces);
    grass->setCheckState(0, Qt::Checked);
    QCOMPARE(window.scene_view()->voxel_face_count(), label_faces);
    window.set_voxel_source(VoxelSource::None);
    QCOMPARE(window.scene_view()->voxel_face_count(), size_t(0));
  }

  // The Visibility layer: the labels' voxels by what generate's masks say
  // was seen; the toggle hides the unobserved voxels of any layer; the
  // Properties panel says who saw the voxel clicked.
  void shows_what_was_observed_and_hides_the_rest() {
    MainWindow window;
    window.show();
    QApplication::setActiveWindow(&window);
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QVERIFY(!window.open_sequence(sequence_, false));
    QVERIFY(!window.open_labels(labels_, false));
    const OccupancyGrid labels = *window.shown_grid();
    QVERIFY(labels.mask("mask_lidar") && labels.mask("mask_camera"));  // read from NNNNNN_masks.npz
    const size_t label_faces = window.scene_view()->voxel_face_count();
    window.set_voxel_source(VoxelSource::Visibility);
    const OccupancyGrid* kinds = window.shown_grid();
    QVERIFY(kinds);
    std::array<size_t, 4> count{};
    for (uint8_t k : kinds->labels()) ++count[std::min<size_t>(k, 3)];
    qInfo("occupied observed %zu, occupied unobserved %zu, observed free %zu", count[1], count[2], count[3]);
    QVERIFY(count[1] > 1000 && count[2] > 100 && count[3] > 10 * count[1]);
    for (size_t v = 0; v < labels.size(); ++v) {
      const bool occupied = labels.labels()[v] != kEmpty;
      const bool seen = (*labels.mask("mask_lidar"))[v] || (*labels.mask("mask_camera"))[v];
      QCOMPARE(int(kinds->labels()[v]), occupied ? (seen ? 1 : 2) : (seen ? 3 : 0));
    }
    QVERIFY2(window.status_text().contains("occupied but unobserved"), qPrintable(window.status_text()));
    QVERIFY(window.scene_view()->voxel_face_count() > 0);
    window.scene_view()->grab_frame().save(tmp_.path() + "/visibility.png");

    // Hide unobserved (Shift+I) on the labels layer: exactly the unobserved voxels go.
    window.set_voxel_source(VoxelSource::Labels);
    QTest::keyClick(&window, Qt::Key_I, Qt::ShiftModifier);
    QVERIFY(window.hides_unobserved());
    const OccupancyGrid* shown = window.shown_grid();
    size_t hidden = 0;
    for (size_t v = 0; v < labels.size(); ++v) {
      const bool seen = (*labels.mask("mask_lidar"))[v] || (*labels.mask("mask_camera"))[v];
      QCOMPARE(shown->labels()[v], seen ? labels.labels()[v] : kEmpty);
      hidden += !seen && labels.labels()[v] != kEmpty;
    }
    QCOMPARE(hidden, count[2]);
    QVERIFY(window.scene_view()->voxel_face_count() < label_faces);
    window.set_hide_unobserved(false);
    QCOMPARE(window.scene_view()->voxel_face_count(), label_faces);

    // Properties: who saw the voxel (one seen by both, one by neither).
    for (size_t w = 0; w < labels.size(); ++w)
      if (labels.labels()[w] != kEmpty && (*labels.mask("mask_lidar"))[w] && (*labels.mask("mask_camera"))[w]) {
        const auto [i, j, k] = window.session().grid_spec().unravel(w);
        window.pick_voxel(VoxelIndex{static_cast<int>(i), static_cast<int>(j), static_cast<int>(k)});
        QVERIFY2(window.properties_text().contains("observed by LiDAR and camera"), qPrintable(window.properties_text()));
        break;
      }
    for (size_t w = 0; w < labels.size(); ++w)
      if (labels.labels()[w] != kEmpty && !(*labels.mask("mask_lidar"))[w] && !(*labels.mask("mask_camera"))[w]) {
        const auto [i, j, k] = window.session().grid_spec().unravel(w);
        window.pick_voxel(VoxelIndex{static_cast<int>(i), static_cast<int>(j), static_cast<int>(k)});
        QVERIFY2(window.properties_text().contains("observed by neither"), qPrintable(window.properties_text()));
        break;
      }
  }

  // eval --per-scan's CSV in the labels folder: each scan's figures beside
  // its name in the scan list; a malformed one is reported, the list kept.
  void the_scan_list_shows_the_per_scan_scores_beside_the_labels() {
    const fs::path labels = labels_.toStdString();
    const std::string stem0 = layout::frame_name(Sequence::open(sequence_.toStdString()).frame(0));
    test::write_bytes(labels / "per_scan.csv", "sequence,stem,none_iou,none_miou,none_voxels,rayiou,truth_occupied,predicted_occupied\n"
                                               ",000000,0.9,0.8213,400000,0.9412,100,90\n,000001,0.5,,400000,,100,0\n");
    {
      MainWindow window;
      window.show();
      QVERIFY(QTest::qWaitForWindowExposed(&window));
      QVERIFY(!window.open_sequence(sequence_, false));
      QCOMPARE(window.scan_list()->item(0)->text(), QString::fromStdString(stem0));
      QVERIFY(!window.open_labels(labels_, false));
      QCOMPARE(window.scan_list()->item(0)->text(), QString::fromStdString(stem0) + "   mIoU 82.1 · RayIoU 94.1");
      QCOMPARE(window.scan_list()->item(1)->text(), QString("000001"));  // no mIoU, no RayIoU
      test::write_bytes(labels / "per_scan.csv", "sequence,stem,none_iou\n,000000,zero\n");
      QVERIFY(!window.open_labels(labels_, false));
      QCOMPARE(window.scan_list()->item(0)->text(), QString::fromStdString(stem0));
      bool told = false;
      for (auto* box : window.findChildren<QMessageBox*>("notification")) told = told || box->text().contains("per-scan scores");
      QVERIFY(told);
    }
    fs::remove(labels / "per_scan.csv");
  }

  void compares_labels_with_the_truth() {
    MainWindow window;
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QVERIFY(!window.open_sequence(sequence_, false));
    QVERIFY(!window.open_labels(labels_, false));
    window.set_voxel_source(VoxelSource::Difference);
    const OccupancyGrid* diff = window.shown_grid();
    QVERIFY(diff);
    size_t same = 0, other = 0;
    for (uint8_t l : diff->labels()) (l == 1 ? same : other) += l != 0;
    QVERIFY(same > 1000);  // most generated voxels agree with the truth
    window.set_compare(true);
    QVERIFY(window.compare_view()->isVisible());
    QVERIFY(window.compare_view()->voxel_face_count() > 1000);
    window.set_compare(false);
    QVERIFY(!window.compare_view()->isVisible());
    // A second labels folder instead of the truth, e.g. another --mode.
    QVERIFY(!window.open_compare_labels(labels_, false));
    window.set_voxel_source(VoxelSource::Labels);
    QCOMPARE(window.compare_view()->voxel_face_count(), window.scene_view()->voxel_face_count());
  }

  void the_z_slice_hides_upper_layers() {
    MainWindow window;
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QVERIFY(!window.open_sequence(sequence_, false));
    const size_t all = window.scene_view()->voxel_face_count();
    window.set_z_slice(12);  // z < 0.6 m: ground and the lowest part of objects
    const size_t sliced = window.scene_view()->voxel_face_count();
    QVERIFY(sliced > 0 && sliced < all);
    window.set_z_slice(-1);
    QCOMPARE(window.scene_view()->voxel_face_count(), all);
  }

  void the_clipping_box_hides_voxels_outside_it() {
    MainWindow window;
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QVERIFY(!window.open_sequence(sequence_, false));
    const size_t all = window.scene_view()->voxel_face_count();
    // A pixel showing a voxel of the far half (i >= 50), before the clipping.
    QWidget* w = window.scene_view()->findChild<QWidget*>();
    QPoint far;
    for (int y = 10; y < w->height() - 10 && far.isNull(); y += 5)
      for (int x = 10; x < w->width() - 10 && far.isNull(); x += 5)
        if (const auto hit = window.scene_view()->pick({x, y}); hit && hit->voxel[0] >= 50) far = {x, y};
    QVERIFY(!far.isNull());
    window.set_clip_box(std::pair{VoxelIndex{0, 0, 0}, VoxelIndex{49, 99, 39}});  // the nearer half ahead
    const size_t clipped = window.scene_view()->voxel_face_count();
    QVERIFY(clipped > 0 && clipped < all);
    const auto through = window.scene_view()->pick(far);  // the far voxel is gone: nothing, or a nearer one
    QVERIFY(!through || through->voxel[0] <= 49);
    window.set_clip_box(std::nullopt);
    QCOMPARE(window.scene_view()->voxel_face_count(), all);
  }

  void generates_the_window_in_the_background_and_can_cancel() {
    const QString config = tmp_.path() + "/fast.yaml";
    QFile file(config);
    QVERIFY(file.open(QIODevice::WriteOnly));
    file.write("depth_ground: 7\ndepth_non_ground: 8\n");
    file.close();
    QSettings().setValue("pipeline/config", config);
    MainWindow window;
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QVERIFY(!window.open_sequence(sequence_, false));
    const QString out = tmp_.path() + "/studio-generated";
    QSignalSpy finished(&window.job(), &BackgroundJob::finished);
    window.generate_current_window(out);
    QVERIFY(window.job().running());
    window.job().cancel();
    window.job().wait();
    QVERIFY(!window.job().running());
    QCOMPARE(finished.count(), 1);
    QCOMPARE(finished.front().at(0).toBool(), false);  // not finished …
    QCOMPARE(finished.front().at(1).toBool(), true);   // … but cancelled
    QCOMPARE(window.voxel_source(), VoxelSource::Truth);  // nothing shown from a cancelled run

    window.generate_current_window(out);
    QVERIFY(window.job().running());
    // The window answers while the job runs: a key moves to the next scan at once.
    // The key goes to the 3D view, as after a click in it: a progress dialog
    // shown and closed under load may hand the focus to a spin box, which
    // keeps the arrow keys for itself (as it should; seen once in CI).
    QApplication::setActiveWindow(&window);
    window.scene_view()->setFocus();
    QTest::keyClick(window.scene_view(), Qt::Key_Right);
    QCOMPARE(window.current_scan(), 1);
    QVERIFY(window.job().running());
    QTest::keyClick(window.scene_view(), Qt::Key_Left);
    window.job().wait();
    QCOMPARE(finished.count(), 2);
    QCOMPARE(finished.back().at(0).toBool(), true);
    QCOMPARE(window.voxel_source(), VoxelSource::Labels);
    QVERIFY(window.shown_grid() && window.shown_grid()->occupied_count() > 1000);
    QVERIFY(QFile::exists(out + "/intermediate/window_000000/aggregated.ply"));
    for (int scan = 0; scan < 4; ++scan) QVERIFY(QFile::exists(out + QString("/%1.npy").arg(scan, 6, 10, QChar('0'))));
    // The cache is reused: a second run finds every scan done.
    const QDateTime written = QFileInfo(out + "/000000.npy").lastModified();
    window.generate_current_window(out);
    window.job().wait();
    QCOMPARE(QFileInfo(out + "/000000.npy").lastModified(), written);
    QSettings().remove("pipeline/config");
  }

  void remembers_recent_sequences() {
    MainWindow window;
    QVERIFY(!window.open_sequence(sequence_, false));
    QCOMPARE(window.recent_sequences().front(), sequence_);
    QVERIFY(window.open_sequence(tmp_.path() + "/missing", false));
    QCOMPARE(window.recent_sequences().front(), sequence_);  // a failed open is not remembered
    QVERIFY(window.cache_folder().contains("generated"));
  }

  void shows_the_pipeline_window_meshes() {
    MainWindow window;
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QVERIFY(!window.open_sequence(sequence_, false));
    QVERIFY(!window.open_labels(labels_, false));
    window.set_voxel_source(VoxelSource::None);
    const QImage before = window.scene_view()->grab_frame();
    window.set_window_layer(1, true);  // the coarse ground mesh
    const QImage after = window.scene_view()->grab_frame();
    int changed = 0;
    for (int y = 0; y < before.height(); y += 2)
      for (int x = 0; x < before.width(); x += 2) changed += before.pixel(x, y) != after.pixel(x, y);
    QVERIFY2(changed > before.width() * before.height() / 40, "the ground mesh did not show");
  }

  void a_click_on_a_voxel_shows_its_properties() {
    MainWindow window;
    window.show();
    QApplication::setActiveWindow(&window);
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QVERIFY(!window.open_sequence(sequence_, false));
    QVERIFY(!window.open_labels(labels_, false));
    window.scene_view()->grab_frame();
    QWidget* vtk_widget = window.scene_view()->findChild<QWidget*>();
    QVERIFY(vtk_widget);
    QPoint target;
    for (int y = vtk_widget->height() / 2; y < vtk_widget->height() && target.isNull(); y += 10)
      if (window.scene_view()->pick({vtk_widget->width() / 2, y})) target = {vtk_widget->width() / 2, y};
    QVERIFY2(!target.isNull(), "no voxel under the lower half of the view");
    QTest::mouseClick(vtk_widget, Qt::LeftButton, Qt::NoModifier, target);
    const QString text = window.properties_text();
    QVERIFY2(text.contains("voxel (") && text.contains("vote confidence"), qPrintable(text));
  }

  void projects_the_scan_onto_the_camera_image() {
    MainWindow window;
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QVERIFY(!window.open_sequence(sequence_, false));
    window.image_view()->set_overlay_opacity(0.0);
    const QImage plain = window.image_view()->composed();
    window.image_view()->set_overlay_opacity(1.0);
    const QImage overlaid = window.image_view()->composed();
    QVERIFY(!plain.isNull());
    int changed = 0;
    for (int y = 0; y < plain.height(); ++y)
      for (int x = 0; x < plain.width(); ++x) changed += plain.pixel(x, y) != overlaid.pixel(x, y);
    QVERIFY(changed > plain.width() * plain.height() / 50);
  }

  void opens_a_sequence_and_steps_through_its_scans() {
    MainWindow window;
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    // Xvfb has no window manager to activate the window; Qt's shortcuts need
    // an active window.
    QApplication::setActiveWindow(&window);
    QVERIFY(!window.open_sequence(sequence_, false));
    QCOMPARE(window.scan_list()->count(), 4);
    QCOMPARE(window.current_scan(), 0);
    QTest::keyClick(&window, Qt::Key_Right);
    QCOMPARE(window.current_scan(), 1);
    QTest::keyClick(&window, Qt::Key_End);
    QCOMPARE(window.current_scan(), 3);
    QTest::keyClick(&window, Qt::Key_Left);
    QCOMPARE(window.current_scan(), 2);
    QVERIFY(window.scene_view()->point_count() > 10000);
  }

  // A switch changes points, guides, window layers and voxels; the 3D view
  // draws them in one frame, not one frame per change.
  void a_scan_switch_draws_the_3d_view_once() {
    MainWindow window;
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QVERIFY(!window.open_sequence(sequence_, false));
    QVERIFY(!window.open_labels(labels_, false));
    window.set_window_layer(1, true);
    QApplication::processEvents();
    for (int scan : {1, 2, 3, 0}) {
      const size_t before = window.scene_view()->render_count();
      window.show_scan(scan);
      QApplication::processEvents();
      QCOMPARE(window.scene_view()->render_count() - before, size_t(1));
    }
  }

  void reports_a_bad_sequence_without_crashing() {
    MainWindow window;
    const auto error = window.open_sequence(tmp_.path() + "/no-such-sequence", false);
    QVERIFY(error);
    QVERIFY(error->contains("sequence folder does not exist"));
    QVERIFY(!window.sequence());
  }

  void renders_the_scan_in_class_colours() {
    MainWindow window;
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QVERIFY(!window.open_sequence(sequence_, false));
    const QImage frame = window.scene_view()->grab_frame();
    QVERIFY(frame.width() > 100 && frame.height() > 100);
    std::set<QRgb> colours;
    for (int y = 0; y < frame.height(); y += 2)
      for (int x = 0; x < frame.width(); x += 2) colours.insert(frame.pixel(x, y));
    if (colours.size() < 4) {
      frame.save(QDir::tempPath() + "/test_studio_actual.png");
      QFAIL("the 3D view is (nearly) uniform; saved test_studio_actual.png in the temp folder");
    }
    // Grass (0,102,0) is the most common class of the synthetic world.
    bool grass = false;
    const Rgb g = Ontology::default_ontology().find_raw(3)->color;
    for (QRgb c : colours) grass |= qRed(c) == g[0] && qGreen(c) == g[1] && qBlue(c) == g[2];
    QVERIFY(grass);
  }
};

int main(int argc, char** argv) {
  wildocc::configure_opengl_surface();
  QApplication app(argc, argv);
  TestStudio test;
  return QTest::qExec(&test, argc, argv);
}
#include "test_studio.moc"
