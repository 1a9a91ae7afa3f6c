// No path loses a labeller's work (issue 34): each fault found by review,
// reproduced through the real window — keys, mouse drags, the journal timer,
// saves — and the files on disk checked afterwards, not only that the
// studio is still alive.
#include <QAction>
#include <QApplication>
#include <QDockWidget>
#include <QSettings>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTest>
#include <QUndoStack>
#include <filesystem>

#include "app/studio/actions/action_registry.h"
#include "app/studio/edit_tools.h"
#include "app/studio/label_editor.h"
#include "app/studio/panels/clip_panel.h"
#include "app/studio/session/studio_session.h"
#include "core/common/progress.h"
#include "core/editing/edit_history.h"
#include "core/editing/edited_labels.h"
#include "core/formats/labels_folder.h"
#include "core/pipeline/generate.h"
#include "tests/gui/studio_driver.h"
#include "tests/support/test_support.h"

using namespace wildocc;
using namespace wildocc::test;
namespace fs = std::filesystem;

namespace {
fs::path path(const QString& folder, const char* file) {
  return fs::path(folder.toStdString()) / file;
}

// Waits past the journal timer (2 s after an edit) until `scan`'s journal is on disk.
bool journal_written(const QString& labels, uint32_t frame) {
  return QTest::qWaitFor([&] { return fs::exists(journal_path(labels.toStdString(), frame)); }, 10000);
}

// A drag over the labels that stays pressed: `during` runs between the moves.
template <typename During>
void drag_with(MainWindow& window, const QPoint& at, During during) {
  QWidget* w = vtk_widget(window);
  QTest::mousePress(w, Qt::LeftButton, Qt::NoModifier, at);
  for (int step = 1; step <= 4; ++step) move_to(w, at + QPoint(4 * step, 0));
  during();
  for (int step = 5; step <= 8; ++step) move_to(w, at + QPoint(4 * step, 0));
  QTest::mouseRelease(w, Qt::LeftButton, Qt::NoModifier, at + QPoint(32, 0));
}
}  // namespace

class TestWorkKept : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;
  QString sequence_, generated_;
  int copies_ = 0;

  QString fresh_labels() { return copy_labels(generated_, tmp_.path(), copies_); }
  void open(MainWindow& window, const QString& labels) { open_window(window, sequence_, labels); }

 private slots:
  void initTestCase() {
    const StudioFixture fixture = make_studio_fixture(tmp_.path(), 6);
    sequence_ = fixture.sequence;
    generated_ = fixture.generated;
  }

  // Fault 1, the repro: the studio opened on a damaged scan, stepped
  // to scan 5, one brush stroke: the journal tick, Ctrl+S and the quit prompt
  // all used to walk into the damaged scan's empty slot and crash.
  void f01_a_damaged_scan_neither_crashes_nor_loses_the_next_stroke() {
    const QString labels = fresh_labels();
    write_bytes(path(labels, "000003.npy"), "\x93NUMPY garbage");
    const OccupancyGrid before = grid_on_disk(path(labels, "000005.npy"));
    MainWindow window;
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QApplication::setActiveWindow(&window);
    QVERIFY(!window.open_sequence(sequence_, false));
    window.show_scan(3);  // --scan 3, then --labels
    QVERIFY(!window.open_labels(labels, false));
    QVERIFY(!window.shown_grid());
    QTest::keyClick(&window, Qt::Key_Right);
    QTest::keyClick(&window, Qt::Key_Right);
    QCOMPARE(window.current_scan(), 5);
    window.scene_view()->grab_frame();
    QVERIFY(paint_a_stroke(window));
    QVERIFY(journal_written(labels, 5));
    QTest::keyClick(&window, Qt::Key_S, Qt::ControlModifier);
    QVERIFY(!window.isWindowModified());
    const OccupancyGrid saved = grid_on_disk(path(labels, "000005.npy"));
    QVERIFY(saved != before && saved == window.editor().grid(5));
    QVERIFY(!fs::exists(journal_path(labels.toStdString(), 5)));
    QCOMPARE(read_bytes(path(labels, "000003.npy")), std::string("\x93NUMPY garbage"));
    QVERIFY(window.close());  // nothing unsaved: no prompt
  }

  // Fault 2: a Save As that fails part-way (the second scan's side file)
  // marks nothing saved: both edits stay dirty, in the old folder, counted by
  // the quit prompt, and Ctrl+S then saves both there.
  void f02_a_failed_save_as_keeps_every_edit_in_the_old_folder() {
    const QString labels = fresh_labels(), elsewhere = tmp_.path() + "/save-as-fails";
    const OccupancyGrid before = grid_on_disk(path(labels, "000001.npy"));
    auto* window = new MainWindow;
    open(*window, labels);
    for (int scan : {1, 2}) {
      window->show_scan(scan);
      window->scene_view()->grab_frame();
      QVERIFY(paint_a_stroke(*window));
    }
    qputenv("WILDOCC_FAIL_WRITES", "000002_provenance");
    QString error;
    QVERIFY(!window->save_labels_as(elsewhere, &error));
    qunsetenv("WILDOCC_FAIL_WRITES");
    QVERIFY2(error.contains("000002_provenance"), qPrintable(error));
    QCOMPARE(window->editor().dirty_scans(), (std::vector<size_t>{1, 2}));
    QCOMPARE(window->editor().folder()->string(), labels.toStdString());
    QVERIFY(window->isWindowModified());
    QVERIFY(grid_on_disk(path(labels, "000001.npy")) == before);
    ModalAnswers answers;
    answers.next(QMessageBox::Cancel);
    QVERIFY(!window->close());
    QCOMPARE(answers.asked, 1);
    QVERIFY2(answers.texts.front().contains("2 scans"), qPrintable(answers.texts.front()));
    QApplication::setActiveWindow(window);
    QTest::keyClick(window, Qt::Key_S, Qt::ControlModifier);
    QVERIFY2(!window->isWindowModified(), qPrintable(window->status_text()));
    QVERIFY(grid_on_disk(path(labels, "000001.npy")) == window->editor().grid(1));
    QVERIFY(grid_on_disk(path(labels, "000002.npy")) == window->editor().grid(2));
    delete window;
  }

  // Fault 3: labels opened by Pipeline › Generate (Ctrl+G) offer the crash
  // journals back; and viewing scans, then editing another, never deletes a
  // journal the studio did not write.
  void f03_generated_labels_offer_their_journals_and_viewing_keeps_them() {
    const QString labels = fresh_labels();
    const uint32_t crashed = 1;
    const OccupancyGrid saved = grid_on_disk(path(labels, "000001.npy"));
    OccupancyGrid edited = saved;
    edited.labels()[1234] = edited.labels()[1234] == 3 ? 4 : 3;
    const std::vector<uint8_t> vote(saved.size(), kFromVote);
    std::vector<uint8_t> manual = vote;
    manual[1234] = kManualEdit;
    write_journal(journal_path(labels.toStdString(), crashed), saved, edited, vote, manual);
    {
      MainWindow window;
      open(window, labels);  // not interactive: nobody asked, so the journal must stay
      window.show_scan(1);
      window.show_scan(0);
      window.scene_view()->grab_frame();
      QVERIFY(paint_a_stroke(window));
      QVERIFY(journal_written(labels, 0));
      QVERIFY(fs::exists(journal_path(labels.toStdString(), crashed)));
    }
    fs::remove(journal_path(labels.toStdString(), 0));
    MainWindow window;
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QVERIFY(!window.open_sequence(sequence_, false));
    ModalAnswers answers;
    answers.next(QMessageBox::Yes);
    window.open_generated(labels);  // what Ctrl+G does with its result
    QTRY_COMPARE_WITH_TIMEOUT(answers.asked, 1, 5000);
    QVERIFY2(answers.texts.front().contains("1 scan "), qPrintable(answers.texts.front()));
    QVERIFY(window.editor().grid(1) == edited);
    QCOMPARE(window.editor().provenance(1)[1234], uint8_t(kManualEdit));
  }

  // Fault 4: a writable folder that cannot be locked (flock fails, as on NFS
  // without locks) opens read-only and says why; a tool used there says so;
  // Save and the editing actions are greyed. A lock file the user may only
  // read is locked read-only: the folder stays editable and held.
  void f04_no_lock_means_read_only_and_a_read_only_lock_file_still_locks() {
    const QString labels = fresh_labels();
    qputenv("WILDOCC_FAIL_LOCK", "flock");
    {
      MainWindow window;
      open(window, labels);
      qunsetenv("WILDOCC_FAIL_LOCK");
      QVERIFY(window.session().read_only_reason());
      QVERIFY2(window.status_text().contains("no lock"), qPrintable(window.status_text()));
      QVERIFY(window.windowTitle().contains(labels) && window.windowTitle().contains("read-only"));
      const OccupancyGrid before = grid_on_disk(path(labels, "000000.npy"));
      QTest::keyClick(&window, Qt::Key_K);
      const QPoint at = pixel_on(window);
      QVERIFY(!at.isNull());
      drag(vtk_widget(window), {at, at + QPoint(30, 0)});
      QVERIFY2(window.status_text().contains("read-only"), qPrintable(window.status_text()));
      QVERIFY(!window.isWindowModified());
      QVERIFY(!window.actions().find("edit.box_relabel")->isEnabled());
      QVERIFY(!window.actions().find("file.save")->isEnabled());
      QVERIFY(!window.save_labels());
      QVERIFY(grid_on_disk(path(labels, "000000.npy")) == before);
    }
    qunsetenv("WILDOCC_FAIL_LOCK");
    FolderLock::acquire(labels.toStdString(), "first");  // leaves .wildocc/lock behind, released
    qputenv("WILDOCC_FAIL_LOCK", "open");                // the lock file is someone else's, mode 0644
    MainWindow window;
    open(window, labels);
    qunsetenv("WILDOCC_FAIL_LOCK");
    QVERIFY(!window.session().read_only_reason());
    QVERIFY(FolderLock::holder_of(labels.toStdString()));  // held, though its holder's name is not ours
    QVERIFY(paint_a_stroke(window));
    QVERIFY(window.save_labels());
  }

  // Fault 6: after crash recovery, the first Ctrl+Z takes back the recovered
  // edits, not the saved step under them (history first, journals on top).
  void f06_undo_after_recovery_takes_back_the_recovered_edits_first() {
    const QString labels = fresh_labels();
    OccupancyGrid saved;
    {
      MainWindow window;
      open(window, labels);
      QVERIFY(paint_a_stroke(window));
      QVERIFY(window.save_labels());
      saved = window.editor().grid(0);
      QTest::keyClick(&window, Qt::Key_3);  // another class: the stroke changes the voxels again
      QVERIFY(paint_a_stroke(window));
      QVERIFY(journal_written(labels, 0));
    }  // gone without saving, as after kill -9: the journal stays
    const OccupancyGrid recovered_expected = [&] {
      const Journal j = read_journal(journal_path(labels.toStdString(), 0), saved.size());
      OccupancyGrid g = saved;
      for (const auto& e : j.entries) g.labels()[e.voxel] = e.label;
      return g;
    }();
    QVERIFY(recovered_expected != saved);
    MainWindow window;
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QApplication::setActiveWindow(&window);
    QVERIFY(!window.open_sequence(sequence_, false));
    ModalAnswers answers;
    answers.next(QMessageBox::Yes);
    QVERIFY(!window.open_labels(labels, true));
    QTRY_COMPARE_WITH_TIMEOUT(answers.asked, 1, 5000);
    QVERIFY(window.editor().grid(0) == recovered_expected);
    QCOMPARE(window.editor().undo_stack()->count(), 2);  // yesterday's step, then the recovery
    QTest::keyClick(&window, Qt::Key_Z, Qt::ControlModifier);
    QVERIFY(window.editor().grid(0) == saved);
    QVERIFY(!window.isWindowModified());
  }

  // Fault 8: a labels folder without grid.yaml is on the sequence's grid,
  // not on the grid of the folder opened before; the clip panel follows.
  void f08_a_folder_without_grid_yaml_is_on_the_sequences_grid() {
    const QString other = tmp_.path() + "/coarse", plain = fresh_labels();
    GridSpec coarse = GridSpec::paper_default();
    coarse.voxel_size *= 2;
    coarse.dims = {coarse.dims[0] / 2, coarse.dims[1] / 2, coarse.dims[2] / 2};
    fs::create_directories(other.toStdString());
    for (const char* stem : {"000000", "000001"}) {
      OccupancyGrid g(coarse.dims);
      g.set(3, 3, 3, 3);
      write_occupancy(path(other, (std::string(stem) + ".npy").c_str()), g, OccupancyFormat::WildOcc, coarse,
                      Ontology::default_ontology());
    }
    record_labels_folder(other.toStdString(), OccupancyFormat::WildOcc, coarse);
    fs::remove(path(plain, "grid.yaml"));
    MainWindow window;
    try {
      open(window, other);
    } catch (const std::exception& e) {
      QFAIL(e.what());
    }
    QCOMPARE(window.session().grid_spec().dims, coarse.dims);
    QCOMPARE(window.clip_panel().spun_box().second[0], coarse.dims[0] - 1);
    QVERIFY(!window.open_labels(plain, false));
    QCOMPARE(window.session().grid_spec().dims, GridSpec::paper_default().dims);
    QCOMPARE(window.session().grid_spec().voxel_size, GridSpec::paper_default().voxel_size);
    QCOMPARE(window.clip_panel().spun_box().second[0], GridSpec::paper_default().dims[0] - 1);
    QVERIFY(window.shown_grid() && *window.shown_grid() == grid_on_disk(path(plain, "000000.npy")));
  }

  // Fault 9: Ctrl+Z and Ctrl+S in the middle of a brush drag end the stroke
  // first: the undo takes back the stroke itself (never the step under it),
  // and the save holds the whole stroke, nothing painted after it.
  void f09_undo_and_save_in_the_middle_of_a_drag_see_whole_strokes() {
    const QString labels = fresh_labels();
    MainWindow window;
    open(window, labels);
    const OccupancyGrid original = window.editor().grid(0);
    const std::vector<uint8_t> original_provenance = window.editor().provenance(0);
    QVERIFY(paint_a_stroke(window));  // step A
    const OccupancyGrid after_a = window.editor().grid(0);
    const std::vector<uint8_t> provenance_a = window.editor().provenance(0);
    QTest::keyClick(&window, Qt::Key_3);
    const QPoint at = pixel_on(window);
    QVERIFY(!at.isNull());
    drag_with(window, at, [&] {
      QVERIFY(window.editor().grid(0) != after_a);  // the stroke is painting
      QTest::keyClick(&window, Qt::Key_Z, Qt::ControlModifier);
    });
    QVERIFY(window.editor().grid(0) == after_a);  // the stroke undone whole; A stays
    QVERIFY(window.editor().provenance(0) == provenance_a);
    QTest::keyClick(&window, Qt::Key_Z, Qt::ControlModifier);
    QVERIFY(window.editor().grid(0) == original);
    QVERIFY(window.editor().provenance(0) == original_provenance);
    QTest::keyClick(&window, Qt::Key_Y, Qt::ControlModifier);
    QVERIFY(window.editor().grid(0) == after_a);
    OccupancyGrid at_save;
    drag_with(window, pixel_on(window), [&] {
      QTest::keyClick(&window, Qt::Key_S, Qt::ControlModifier);
      at_save = window.editor().grid(0);
    });
    QVERIFY(at_save != after_a);
    QVERIFY(grid_on_disk(path(labels, "000000.npy")) == at_save);
    QVERIFY(window.editor().grid(0) == at_save);  // nothing painted after the save's end of stroke
    QVERIFY(!window.isWindowModified());
  }

  // Fault 10: predictions asked for with no sequence open are refused (the
  // studio used to dereference the missing sequence); with one, each shown
  // scan reads its own prediction, on the session's grid, one in memory.
  void f10_predictions_follow_the_shown_scan_and_need_a_sequence() {
    const QString predictions = fresh_labels();
    fs::remove(path(predictions, "000001.npy"));
    {
      MainWindow window;
      QVERIFY(window.open_sequence(tmp_.path() + "/no-such-sequence", false));
      const auto error = window.set_predictions_folder(predictions);
      QVERIFY(error && error->contains("open a sequence"));
    }
    MainWindow window;
    open(window, fresh_labels());
    QVERIFY(!window.set_predictions_folder(predictions));
    QVERIFY(window.has_prediction(0));
    window.show_scan(2);
    QVERIFY(window.has_prediction(2) && !window.has_prediction(0));
    window.show_scan(1);
    QVERIFY2(window.status_text().contains("no OFFOcc prediction"), qPrintable(window.status_text()));
    QVERIFY(!window.has_prediction(1));
  }

  // Fault 11: a history.bin whose voxel index lies outside the grid is
  // dropped with a message; Ctrl+Z then has nothing to write out of bounds.
  void f11_a_damaged_history_is_dropped_with_a_message() {
    const QString labels = fresh_labels();
    const OccupancyGrid saved = grid_on_disk(path(labels, "000000.npy"));
    EditHistory history;
    history.saved_hash[0] = grid_hash(saved);
    EditStep step{"Paint", {}};
    EditStep::Part part{0, {}, {kFromVote}, {kManualEdit}};
    part.edit.changes.push_back({2000000000u, 0, 3});
    step.parts.push_back(part);
    history.steps.push_back(step);
    write_edit_history(edit_history_path(labels.toStdString()), history);
    MainWindow window;
    open(window, labels);
    QCOMPARE(window.editor().undo_stack()->count(), 0);
    QVERIFY2(window.status_text().contains("not restored"), qPrintable(window.status_text()));
    QTest::keyClick(&window, Qt::Key_Z, Qt::ControlModifier);
    QVERIFY(window.editor().grid(0) == saved && !window.isWindowModified());
  }

  // Fault 12: Save As takes the old folder's journals of the edits it saved
  // with it (reopening the old folder offers nothing) and counts the scans
  // it wrote.
  void f12_save_as_leaves_no_journal_behind_and_counts_what_it_wrote() {
    const QString labels = fresh_labels(), elsewhere = tmp_.path() + "/saved-as";
    MainWindow window;
    open(window, labels);
    QVERIFY(paint_a_stroke(window));
    QVERIFY(journal_written(labels, 0));
    const OccupancyGrid painted = window.editor().grid(0);
    QVERIFY(window.save_labels_as(elsewhere));
    QVERIFY2(window.status_text().contains("saved 6 scans"), qPrintable(window.status_text()));
    QVERIFY(!fs::exists(journal_path(labels.toStdString(), 0)));
    QVERIFY(grid_on_disk(path(elsewhere, "000000.npy")) == painted);
    for (const char* stem : {"000003.npy", "000005_vote.npz", "grid.yaml", "manifest.json"})
      QCOMPARE(read_bytes(path(elsewhere, stem)), read_bytes(path(labels, stem)));
    QVERIFY(window.windowTitle().contains(elsewhere));
    MainWindow again;
    again.show();
    QVERIFY(QTest::qWaitForWindowExposed(&again));
    QVERIFY(!again.open_sequence(sequence_, false));
    ModalAnswers answers;
    answers.next(QMessageBox::Yes);
    QVERIFY(!again.open_labels(labels, true));
    QTest::qWait(300);
    QCOMPARE(answers.asked, 0);  // nothing to restore there
  }

  // What a labeller met besides: the first voxel click does not widen the
  // left dock (the 3D view stays under the cursor); the prompts count right.
  void also_the_properties_do_not_widen_the_dock() {
    MainWindow window;
    open(window, fresh_labels());
    auto* dock = window.findChild<QDockWidget*>("properties");
    QVERIFY(dock);
    const int width = dock->width(), view_x = window.scene_view()->mapTo(&window, QPoint(0, 0)).x();
    const QPoint at = pixel_on(window);
    QTest::mouseClick(vtk_widget(window), Qt::LeftButton, Qt::NoModifier, at);
    QTRY_VERIFY_WITH_TIMEOUT(window.properties_text().contains("confidence"), 3000);
    QApplication::processEvents();
    QCOMPARE(dock->width(), width);
    QCOMPARE(window.scene_view()->mapTo(&window, QPoint(0, 0)).x(), view_x);
  }
};

int main(int argc, char** argv) {
  QApplication app(argc, argv);
  TestWorkKept test;
  return QTest::qExec(&test, argc, argv);
}
#include "test_work_kept.moc"
