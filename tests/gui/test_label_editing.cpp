// Manual label cleanup through the real studio window: tools driven by mouse
// and keys, undo/redo, saving, locks, exact lasso selection, propagation
// across the window, the review queue, and a studio process killed mid-edit
// and mid-save.
#include <QtTest/QtTest>

#include <QMessageBox>
#include <QPolygonF>
#include <QProcess>
#include <QPushButton>
#include <QSettings>
#include <QStandardPaths>
#include <QTimer>
#include <QTreeWidget>
#include <QUndoStack>
#include <random>
#include <set>

#include "app/studio/edit_tools.h"
#include "app/studio/label_editor.h"
#include "app/studio/main_window.h"
#include "core/common/progress.h"
#include "core/editing/edited_labels.h"
#include "core/formats/occupancy_io.h"
#include "core/ontology/ontology.h"
#include "core/pipeline/generate.h"
#include "core/rellis/sequence.h"
#include "tests/gui/studio_driver.h"
#include "tests/support/test_support.h"
#include "widgets/jobs/background_job.h"
#include "widgets/views/scene_view.h"

using namespace wildocc;
using namespace wildocc::test;
namespace fs = std::filesystem;

namespace {
uint8_t class_id(const char* name) {
  return Ontology::default_ontology().find_occupancy(name)->id;
}

size_t count_label(const OccupancyGrid& grid, uint8_t label) {
  return static_cast<size_t>(std::count(grid.labels().begin(), grid.labels().end(), label));
}

std::set<uint32_t> changed_voxels(const OccupancyGrid& a, const OccupancyGrid& b) {
  std::set<uint32_t> out;
  for (size_t v = 0; v < a.size(); ++v)
    if (a.labels()[v] != b.labels()[v]) out.insert(static_cast<uint32_t>(v));
  return out;
}

}  // namespace

class TestLabelEditing : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;
  QString sequence_, generated_;
  int copies_ = 0;

  QString fresh_labels() { return copy_labels(generated_, tmp_.path(), copies_); }

  void open(MainWindow& window, const QString& labels) { open_window(window, sequence_, labels); }

 private slots:
  void initTestCase() {
    const StudioFixture fixture = make_studio_fixture(tmp_.path(), 4);
    sequence_ = fixture.sequence;
    generated_ = fixture.generated;
  }

  // A labels folder whose .journal cannot be created (here: a file is in its
  // way, which stops root too): one stroke, the journal timer fires, and the
  // studio keeps running with the edit, warns once, and still saves.
  void an_unwritable_journal_keeps_the_studio_and_the_edits() {
    const QString labels = fresh_labels();
    test::write_bytes(fs::path(labels.toStdString()) / ".journal", "not a folder");
    MainWindow window;
    open(window, labels);
    QSignalSpy failures(&window.editor(), &LabelEditor::journal_failed);
    window.edit_tools().set_radius(3);
    const OccupancyGrid original = window.editor().grid(0);
    QVERIFY(paint_a_stroke(window));
    const OccupancyGrid painted = window.editor().grid(0);
    QVERIFY(!changed_voxels(original, painted).empty());
    QTRY_COMPARE_WITH_TIMEOUT(failures.count(), 1, 10000);
    QVERIFY(failures.front().front().toString().contains(".journal"));
    QTest::qWait(4500);  // two more tries: still one warning, still running
    QCOMPARE(failures.count(), 1);
    QVERIFY(window.editor().grid(0) == painted);
    QVERIFY(window.isWindowModified());
    QTest::keyClick(&window, Qt::Key_S, Qt::ControlModifier);
    QVERIFY(!window.isWindowModified());
    const OccupancyGrid saved =
        read_occupancy(fs::path(labels.toStdString()) / "000000.npy", OccupancyFormat::WildOcc,
                       GridSpec::paper_default(), Ontology::default_ontology());
    QVERIFY(saved == painted);
  }

  // A labels folder with a malformed grid.yaml is refused with its name and
  // the reason; the folder open before stays open, with its edits.
  void a_malformed_grid_yaml_leaves_the_open_folder_and_its_edits() {
    const QString labels = fresh_labels(), broken = fresh_labels();
    test::write_bytes(fs::path(broken.toStdString()) / "grid.yaml", "grid: {range: [0, 1\n");
    MainWindow window;
    open(window, labels);
    QVERIFY(paint_a_stroke(window));
    const OccupancyGrid painted = window.editor().grid(0);
    const auto error = window.open_labels(broken, false);
    QVERIFY(error);
    QVERIFY2(error->contains("grid.yaml") && error->contains("invalid"), qPrintable(*error));
    QVERIFY(window.editor().grid(0) == painted);
    QVERIFY(window.isWindowModified());
  }

  // Pipeline › Generate replaces the open labels: with unsaved edits it asks
  // first; Cancel keeps everything as it is, Save writes them before the run.
  void generate_with_unsaved_edits_asks_first() {
    const QString labels = fresh_labels();
    MainWindow window;
    open(window, labels);
    QVERIFY(paint_a_stroke(window));
    const OccupancyGrid painted = window.editor().grid(0);
    const QString out = tmp_.path() + "/generated-from-studio";
    int asked = 0;
    auto answer = [&](QMessageBox::StandardButton button) {
      QTimer::singleShot(50, [&asked, button] {
        auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget());
        if (!box) return;
        ++asked;
        box->button(button)->click();
      });
    };
    answer(QMessageBox::Cancel);
    window.generate_current_window(out);
    QCOMPARE(asked, 1);
    QVERIFY(!window.job().running());
    QVERIFY(window.isWindowModified() && window.editor().grid(0) == painted);
    answer(QMessageBox::Save);
    window.generate_current_window(out);
    QCOMPARE(asked, 2);
    QVERIFY(window.job().running());
    const OccupancyGrid saved =
        read_occupancy(fs::path(labels.toStdString()) / "000000.npy", OccupancyFormat::WildOcc,
                       GridSpec::paper_default(), Ontology::default_ontology());
    QVERIFY(saved == painted);
    window.job().wait();
    QTRY_VERIFY(QFile::exists(out + "/000000.npy"));
  }

  void brush_undo_redo_save_and_reload_give_the_same_grid() {
    const QString labels = fresh_labels();
    MainWindow window;
    open(window, labels);
    QTest::keyClick(&window, Qt::Key_K);
    QCOMPARE(window.edit_tools().tool(), EditTool::Paint);
    QTest::keyClick(&window, Qt::Key_3);
    QCOMPARE(window.edit_tools().label(), class_id("bush"));
    window.edit_tools().set_radius(3);
    const OccupancyGrid original = window.editor().grid(0);
    const QPoint at = pixel_on(window);
    QVERIFY(!at.isNull());
    drag(vtk_widget(window), {at, at + QPoint(40, 0), at + QPoint(40, 15)});
    const OccupancyGrid painted = window.editor().grid(0);
    const auto changed = changed_voxels(original, painted);
    QVERIFY2(changed.size() > 10, qPrintable(QString::number(changed.size())));
    for (uint32_t v : changed) QCOMPARE(painted.labels()[v], class_id("bush"));
    QVERIFY(window.isWindowModified());
    QCOMPARE(window.editor().undo_stack()->count(), 1);  // a stroke is one undo step
    QVERIFY(*window.shown_grid() == painted);            // the view shows the edit

    QTest::keyClick(&window, Qt::Key_Z, Qt::ControlModifier);
    QVERIFY(window.editor().grid(0) == original);
    QTest::keyClick(&window, Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);
    QVERIFY(window.editor().grid(0) == painted);
    QTest::keyClick(&window, Qt::Key_S, Qt::ControlModifier);
    QVERIFY(!window.isWindowModified());

    const GridSpec spec = GridSpec::paper_default();
    const Ontology& ontology = Ontology::default_ontology();
    const uint32_t frame = window.sequence()->frame(0);
    QVERIFY(read_occupancy(edited_path(labels.toStdString(), frame), OccupancyFormat::WildOcc, spec,
                           ontology) == painted);
    QVERIFY(read_occupancy(automatic_path(labels.toStdString(), frame), OccupancyFormat::WildOcc, spec,
                           ontology) == original);
    const auto provenance = read_provenance(labels.toStdString(), frame, painted.size());
    for (uint32_t v : changed) QCOMPARE(provenance[v], uint8_t(kManualEdit));

    MainWindow reopened;
    open(reopened, labels);
    QVERIFY(reopened.editor().grid(0) == painted);
    QVERIFY(*reopened.shown_grid() == painted);
  }

  void a_lasso_selects_exactly_the_voxels_whose_centres_it_encloses() {
    MainWindow window;
    open(window, fresh_labels());
    QTest::keyClick(&window, Qt::Key_Y);
    QCOMPARE(window.edit_tools().tool(), EditTool::Lasso);
    window.edit_tools().set_front_only(false);
    const uint8_t rubble = class_id("rubble");
    window.edit_tools().set_label(rubble);
    QWidget* w = vtk_widget(window);
    const QPoint c(w->width() / 2, w->height() * 3 / 5);
    const std::vector<QPoint> lasso{c + QPoint(-90, -40), c + QPoint(10, -70), c + QPoint(100, -20),
                                    c + QPoint(60, 60),   c + QPoint(-20, 30), c + QPoint(-80, 70)};
    std::vector<QPoint> path = lasso;
    path.push_back(lasso.front());
    const OccupancyGrid before = window.editor().grid(0);
    const std::vector<QPoint> traced = drag(w, path);
    // The expectation: VTK's own world → display transform and Qt's polygon
    // test over the path the mouse took.
    const GridSpec spec = GridSpec::paper_default();
    QPolygonF polygon;
    for (const QPoint& p : traced) polygon << QPointF(p);
    std::set<uint32_t> expected;
    for (size_t v = 0; v < before.size(); ++v) {
      const uint8_t l = before.labels()[v];
      if (l == kEmpty || l == kIgnore || l == rubble) continue;
      const VoxelIndex i = spec.unravel(v);
      const auto p = window.scene_view()->widget_position(spec.center(i[0], i[1], i[2]));
      if (p && polygon.containsPoint(*p, Qt::OddEvenFill)) expected.insert(static_cast<uint32_t>(v));
    }
    QVERIFY(expected.size() > 50);
    const auto changed = changed_voxels(before, window.editor().grid(0));
    QCOMPARE(changed.size(), expected.size());
    QVERIFY(changed == expected);

    // Front-most only: a subset, and seen from the camera.
    QTest::keyClick(&window, Qt::Key_Z, Qt::ControlModifier);
    window.edit_tools().set_front_only(true);
    drag(w, path);
    const auto front = changed_voxels(before, window.editor().grid(0));
    QVERIFY(!front.empty() && front.size() < changed.size());
    QVERIFY(std::includes(changed.begin(), changed.end(), front.begin(), front.end()));
  }

  void a_locked_class_survives_the_brush() {
    MainWindow window;
    open(window, fresh_labels());
    const uint8_t grass = class_id("grass");
    const OccupancyGrid original = window.editor().grid(0);
    const QPoint at = pixel_on(window, grass);
    QVERIFY(!at.isNull());
    QTest::keyClick(&window, Qt::Key_E);
    QCOMPARE(window.edit_tools().tool(), EditTool::Erase);
    window.edit_tools().set_radius(5);
    const std::vector<QPoint> stroke{at, at + QPoint(60, 0)};
    drag(vtk_widget(window), stroke);
    QVERIFY(count_label(window.editor().grid(0), grass) < count_label(original, grass));  // unlocked: erased
    QTest::keyClick(&window, Qt::Key_Z, Qt::ControlModifier);
    QVERIFY(window.editor().grid(0) == original);

    for (int r = 0; r < window.legend()->topLevelItemCount(); ++r)
      if (window.legend()->topLevelItem(r)->text(0) == "grass")
        window.legend()->topLevelItem(r)->setCheckState(2, Qt::Checked);
    drag(vtk_widget(window), stroke);
    QCOMPARE(count_label(window.editor().grid(0), grass), count_label(original, grass));
    for (uint32_t v : changed_voxels(original, window.editor().grid(0)))
      QVERIFY(original.labels()[v] != grass);
  }

  void a_fix_applied_to_the_window_changes_the_same_place_in_the_other_scans() {
    MainWindow window;
    open(window, fresh_labels());
    window.show_scan(1);
    window.scene_view()->grab_frame();
    const uint8_t tree = class_id("tree");
    const QPoint at = pixel_on(window, tree);
    QVERIFY2(!at.isNull(), "no tree in view");
    std::vector<OccupancyGrid> before;
    for (size_t s = 0; s < 4; ++s) before.push_back(window.editor().grid(s));
    QTest::keyClick(&window, Qt::Key_V);
    QTest::mouseClick(vtk_widget(window), Qt::LeftButton, Qt::ShiftModifier, at);  // flood clear the tree
    const auto erased = changed_voxels(before[1], window.editor().grid(1));
    QVERIFY(erased.size() > 5);

    const size_t carried = window.apply_last_edit_to_window(false);
    QVERIFY(carried > 0);
    const GridSpec spec = GridSpec::paper_default();
    const Sequence& seq = *window.sequence();
    const auto world = [&](size_t scan, uint32_t v) {
      const VoxelIndex i = spec.unravel(v);
      return Eigen::Vector3d(seq.poses()[scan] * spec.sensor_to_ego.inverse() *
                             spec.center(i[0], i[1], i[2]));
    };
    size_t scans_changed = 0, total = 0;
    for (size_t s : {0, 2, 3}) {
      const auto changed = changed_voxels(before[s], window.editor().grid(s));
      scans_changed += !changed.empty();
      total += changed.size();
      for (uint32_t v : changed) {
        QCOMPARE(before[s].labels()[v], tree);                  // only tree voxels change …
        QCOMPARE(window.editor().grid(s).labels()[v], kEmpty);  // … to empty
        double nearest = 1e9;                                   // … where scan 1's tree was
        for (uint32_t e : erased) nearest = std::min(nearest, (world(s, v) - world(1, e)).norm());
        QVERIFY2(nearest < 0.2, qPrintable(QString::number(nearest)));
      }
    }
    QCOMPARE(total, carried);
    QVERIFY(scans_changed >= 2);
    QTest::keyClick(&window, Qt::Key_Z, Qt::ControlModifier);  // one undo for all of it
    for (size_t s : {0, 2, 3}) QVERIFY(window.editor().grid(s) == before[s]);
    QVERIFY(window.editor().grid(1) != before[1]);
  }

  void the_review_queue_walks_the_uncertain_voxels() {
    MainWindow window;
    open(window, fresh_labels());
    window.set_review_threshold(0.7);
    QVERIFY(window.review_queue_size() > 3);
    QCOMPARE(window.reviewed_count(), size_t(0));
    QTest::keyClick(&window, Qt::Key_BracketRight);
    const auto first = window.review_current();
    QVERIFY(first);
    QVERIFY(window.properties_text().contains(
        QString("voxel (%1, %2, %3)").arg((*first)[0]).arg((*first)[1]).arg((*first)[2])));
    QVERIFY(window.properties_text().contains("vote confidence"));
    QTest::keyClick(&window, Qt::Key_BracketRight);
    QVERIFY(window.review_current() != first);
    QTest::keyClick(&window, Qt::Key_BracketLeft);
    QCOMPARE(window.review_current(), first);
    QCOMPARE(window.reviewed_count(), size_t(2));
    // The camera flew there: the voxel is under the view's centre.
    QWidget* w = vtk_widget(window);
    const auto p = window.scene_view()->widget_position(
        GridSpec::paper_default().center((*first)[0], (*first)[1], (*first)[2]));
    QVERIFY(p && std::abs(p->x() - w->width() / 2.0) < 3 && std::abs(p->y() - w->height() / 2.0) < 3);
  }

  // Two studios on one folder (issue 39, item 5): a second studio process
  // (bob) holds scan 1 with unsaved edits; this window (ana) sees it
  // read-only with bob named, its brush refused, and edits and saves scan 0
  // meanwhile. Bob saves: both edits are on disk, this window shows bob's
  // labels on scan 1 and edits over them. A killed holder's scan is taken over.
  void two_studios_edit_different_scans_of_one_folder() {
    const QString labels = fresh_labels();
    const fs::path dir = labels.toStdString();
    QProcess bob;
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.insert("WILDOCC_USER", "bob");
    bob.setProcessEnvironment(env);
    bob.start(WILDOCC_EDIT_CHILD, {"hold", sequence_, labels, "1"});
    QVERIFY(bob.waitForStarted(-1));
    QByteArray out;
    while (!out.contains("HELD") && bob.waitForReadyRead(-1)) out += bob.readAllStandardOutput();
    QVERIFY2(out.contains("HELD"), out.constData());

    qputenv("WILDOCC_USER", "ana");
    MainWindow window;
    window.set_review_user("ana");
    open(window, labels);
    window.show_scan(1);
    QVERIFY2(window.status_text().contains("read-only: being edited by bob"), qPrintable(window.status_text()));
    const OccupancyGrid before = window.editor().grid(1);
    QSignalSpy told(&window.edit_tools(), &EditTools::message);
    QVERIFY(paint_a_stroke(window));
    QVERIFY(window.editor().grid(1) == before);
    QVERIFY(!told.isEmpty() && told.back().front().toString().contains("being edited by bob"));

    window.show_scan(0);
    QVERIFY(paint_a_stroke(window));
    const OccupancyGrid painted = window.editor().grid(0);
    QVERIFY(window.save_labels());
    bob.write("save\n");
    QVERIFY(bob.waitForFinished(-1));
    QCOMPARE(bob.exitCode(), 0);
    const OccupancyGrid bobs = grid_on_disk(edited_path(dir, 1));
    QVERIFY(bobs != before);
    QVERIFY(grid_on_disk(edited_path(dir, 0)) == painted);  // ana's save kept, bob's did not touch it

    window.show_scan(1);  // read again: bob saved it since
    QVERIFY(window.editor().grid(1) == bobs);
    QVERIFY(paint_a_stroke(window));
    const OccupancyGrid both = window.editor().grid(1);
    QVERIFY(both != bobs);
    QVERIFY(window.save_labels());
    QVERIFY(grid_on_disk(edited_path(dir, 1)) == both);
    QVERIFY(grid_on_disk(edited_path(dir, 0)) == painted);

    // A holder killed with its edits unsaved: its scan is taken over, with a notice.
    QProcess killed;
    killed.setProcessEnvironment(env);
    killed.start(WILDOCC_EDIT_CHILD, {"hold", sequence_, labels, "2"});
    QVERIFY(killed.waitForStarted(-1));
    out.clear();
    while (!out.contains("HELD") && killed.waitForReadyRead(-1)) out += killed.readAllStandardOutput();
    killed.kill();
    killed.waitForFinished(-1);
    QSignalSpy notices(&window.editor(), &LabelEditor::lock_notice);
    window.show_scan(2);
    QVERIFY(!window.status_text().contains("read-only"));
    QVERIFY(paint_a_stroke(window));
    QVERIFY(window.editor().grid(2) != grid_on_disk(edited_path(dir, 2)));
    QCOMPARE(notices.count(), 1);
    QVERIFY(notices.front().front().toString().contains("taken over"));
    QVERIFY(window.save_labels());
  }

  void edits_of_a_killed_studio_are_restored() {
    const QString labels = fresh_labels();
    const OccupancyGrid saved = read_occupancy(edited_path(labels.toStdString(), 0), OccupancyFormat::WildOcc,
                                               GridSpec::paper_default(), Ontology::default_ontology());
    QProcess child;
    child.start(WILDOCC_EDIT_CHILD, {"edit", sequence_, labels});
    QVERIFY(child.waitForStarted(-1));
    QByteArray out;
    while (!out.contains("JOURNALED") && child.waitForReadyRead(-1)) out += child.readAllStandardOutput();
    QVERIFY2(out.contains("JOURNALED"), out.constData());
    child.kill();  // SIGKILL: no chance to save or clean up
    child.waitForFinished(-1);

    MainWindow window;
    open(window, labels);
    QCOMPARE(window.editor().pending_recovery(), std::vector<size_t>{0});
    QVERIFY(window.editor().grid(0) == saved);  // nothing applied until asked
    QVERIFY(window.editor().restore() > 100);
    const OccupancyGrid& restored = window.editor().grid(0);
    const GridSpec spec = GridSpec::paper_default();
    for (size_t v = 0; v < restored.size(); ++v) {
      if (saved.labels()[v] == kEmpty) continue;
      QCOMPARE(restored.labels()[v], uint8_t(spec.unravel(v)[0] <= 49 ? 8 : saved.labels()[v]));
    }
    QVERIFY(window.isWindowModified());
    QVERIFY(window.save_labels());
    QVERIFY(window.editor().pending_recovery().empty());
  }

  void a_studio_killed_while_saving_leaves_a_whole_file() {
    const QString labels = fresh_labels();
    const GridSpec spec = GridSpec::paper_default();
    const Ontology& ontology = Ontology::default_ontology();
    const OccupancyGrid original =
        read_occupancy(edited_path(labels.toStdString(), 0), OccupancyFormat::WildOcc, spec, ontology);
    std::mt19937 rng(11);
    for (int round = 0; round < 3; ++round) {
      QProcess child;
      child.start(WILDOCC_EDIT_CHILD, {"save", sequence_, labels});
      QVERIFY(child.waitForStarted(-1));
      QByteArray out;
      const QByteArray wanted = "SAVED " + QByteArray::number(2 + round);
      while (!out.contains(wanted) && child.waitForReadyRead(-1)) out += child.readAllStandardOutput();
      QVERIFY2(out.contains(wanted), out.constData());
      QThread::usleep(rng() % 30000);  // somewhere inside a later save
      child.kill();
      child.waitForFinished(-1);
      const OccupancyGrid on_disk =
          read_occupancy(edited_path(labels.toStdString(), 0), OccupancyFormat::WildOcc, spec, ontology);
      // Either of the two states the child alternates between, never a mix or a torn file.
      uint8_t state = 0;
      for (size_t v = 0; v < on_disk.size(); ++v) {
        if (original.labels()[v] == kEmpty || spec.unravel(v)[0] > 49) {
          QCOMPARE(on_disk.labels()[v], original.labels()[v]);
          continue;
        }
        if (state == 0) state = on_disk.labels()[v];
        QCOMPARE(on_disk.labels()[v], state);
      }
      QVERIFY(state == 6 || state == 8);
      QVERIFY(read_occupancy(automatic_path(labels.toStdString(), 0), OccupancyFormat::WildOcc, spec,
                             ontology) == original);
    }
  }
};

QTEST_MAIN(TestLabelEditing)
#include "test_label_editing.moc"
