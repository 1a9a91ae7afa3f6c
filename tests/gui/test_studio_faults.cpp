// The faults of a labeller's real day, through the real window: an
// unwritable journal or save target, malformed files in the labels folder,
// quitting with unsaved edits; and what must survive a restart (review
// progress, undo history) and every action listed and re-keyable.
#include <QAction>
#include <QApplication>
#include <QDialog>
#include <QPushButton>
#include <QSettings>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTest>
#include <QTextBrowser>
#include <QUndoStack>
#include <filesystem>

#include "app/studio/actions/action_registry.h"
#include "app/studio/edit_tools.h"
#include "app/studio/label_editor.h"
#include "app/studio/panels/review_panel.h"
#include "core/common/progress.h"
#include "core/editing/edited_labels.h"
#include "core/formats/npz.h"
#include "core/pipeline/generate.h"
#include "tests/gui/studio_driver.h"
#include "tests/support/test_support.h"

using namespace wildocc;
using namespace wildocc::test;
namespace fs = std::filesystem;

class TestStudioFaults : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;
  QString sequence_, generated_;
  int copies_ = 0;

  QString fresh_labels() { return copy_labels(generated_, tmp_.path(), copies_); }
  static fs::path path(const QString& folder, const char* file) {
    return fs::path(folder.toStdString()) / file;
  }

  void open(MainWindow& window, const QString& labels) { open_window(window, sequence_, labels); }
  // For the person closing the issue: what the studio showed.
  void keep_screenshot(MainWindow& window, const QString& name) {
    window.grab().save(QString(WILDOCC_SCREENSHOT_DIR) + "/" + name + ".png");
  }

 private slots:
  void initTestCase() {
    const StudioFixture fixture = make_studio_fixture(tmp_.path(), 4);
    sequence_ = fixture.sequence;
    generated_ = fixture.generated;
  }

  // The journal cannot be created (a file in its way stops root too): the
  // studio warns, offers Save As, and Save As writes every scan elsewhere and
  // edits there; the first folder is left as it was.
  void an_unwritable_journal_offers_save_as_another_folder() {
    const QString labels = fresh_labels();
    write_bytes(path(labels, ".journal"), "not a folder");
    const OccupancyGrid before = grid_on_disk(path(labels, "000000.npy"));
    MainWindow window;
    open(window, labels);
    QSignalSpy failures(&window.editor(), &LabelEditor::journal_failed);
    QVERIFY(paint_a_stroke(window));
    const OccupancyGrid painted = window.editor().grid(0);
    QVERIFY(painted != before);
    QTRY_COMPARE_WITH_TIMEOUT(failures.count(), 1, 10000);
    QVERIFY(window.status_text().contains("NOT journaled"));
    auto* offer = window.findChild<QPushButton*>("save_as_offer");
    QVERIFY(offer && offer->isVisible());
    keep_screenshot(window, "journal-unwritable");
    const QString elsewhere = tmp_.path() + "/saved-elsewhere";
    QVERIFY(window.save_labels_as(elsewhere));
    QVERIFY(!window.isWindowModified() && !offer->isVisible());
    QVERIFY(grid_on_disk(path(elsewhere, "000000.npy")) == painted);
    QVERIFY(grid_on_disk(path(elsewhere, "000001.npy")) ==
            grid_on_disk(path(labels, "000001.npy")));  // unedited scans too
    QVERIFY(fs::exists(path(elsewhere, "grid.yaml")));
    QVERIFY(grid_on_disk(path(labels, "000000.npy")) == before);
    QTest::keyClick(&window, Qt::Key_2);  // another class: the stroke changes the voxels again
    QVERIFY(paint_a_stroke(window));      // editing goes on in the new folder, whose journal works
    QVERIFY(window.isWindowModified());
    QTRY_VERIFY_WITH_TIMEOUT(fs::exists(journal_path(elsewhere.toStdString(), 0)), 10000);
  }

  // Saving fails (the provenance side file's place is taken by a folder, then
  // a full disk): the grid on disk stays the old one, the edits stay, the user
  // is told why.
  void a_failed_save_keeps_the_old_file_and_the_edits() {
    const QString labels = fresh_labels();
    const OccupancyGrid before = grid_on_disk(path(labels, "000000.npy"));
    MainWindow window;
    open(window, labels);
    QVERIFY(paint_a_stroke(window));
    const OccupancyGrid painted = window.editor().grid(0);
    write_bytes(path(labels, "000000_provenance.npz") / "in-the-way",
                "x");  // the disk changes under the studio
    QString error;
    QVERIFY(!window.save_labels(&error));
    QVERIFY2(error.contains("000000_provenance.npz"), qPrintable(error));
    QVERIFY(window.status_text().contains("not saved"));
    keep_screenshot(window, "save-failed");
    QVERIFY(grid_on_disk(path(labels, "000000.npy")) == before);
    QVERIFY(window.isWindowModified() && window.editor().grid(0) == painted);
    fs::remove_all(path(labels, "000000_provenance.npz"));
    qputenv("WILDOCC_FAIL_WRITES", "000000.npy");  // now the disk is full as the grid is written
    QVERIFY(!window.save_labels(&error));
    qunsetenv("WILDOCC_FAIL_WRITES");
    QVERIFY2(error.contains("No space left on device"), qPrintable(error));
    QVERIFY(grid_on_disk(path(labels, "000000.npy")) == before);
    QVERIFY(window.isWindowModified() && window.editor().grid(0) == painted);
    for (const auto& entry : fs::directory_iterator(path(labels, "")))
      QVERIFY2(entry.path().filename().string().find(".tmp-") == std::string::npos, entry.path().c_str());
    QVERIFY(window.save_labels());  // the disk is fixed: the same edits save
    QVERIFY(grid_on_disk(path(labels, "000000.npy")) == painted);
  }

  // Another process (a second studio, `wildocc generate`) holds the labels
  // folder: the labels open read-only and say who holds them; once that
  // process is gone (killed: its lock file stays), they open for editing.
  void labels_held_by_another_process_open_read_only() {
    const QString labels = fresh_labels();
    const OccupancyGrid before = grid_on_disk(path(labels, "000000.npy"));
    auto other = start_lock_holder(labels.toStdString());
    {
      MainWindow window;
      open(window, labels);
      const QString status = window.status_text();
      QVERIFY2(status.contains("read-only") && status.contains("pid " + QString::number(other->processId()) + " on "),
               qPrintable(status));
      QVERIFY(window.windowTitle().contains("read-only"));
      keep_screenshot(window, "read-only");
      QVERIFY(window.shown_grid() && window.shown_grid()->occupied_count() > 0);  // the labels show
      QVERIFY(paint_a_stroke(window));
      QVERIFY(!window.isWindowModified() && !window.editor().dirty());
      QVERIFY(!window.save_labels());
    }
    QVERIFY(grid_on_disk(path(labels, "000000.npy")) == before);
    other->kill();
    QVERIFY(other->waitForFinished(-1));
    MainWindow window;
    open(window, labels);
    QVERIFY(!window.status_text().contains("read-only"));
    QVERIFY(paint_a_stroke(window));
    QVERIFY(window.editor().dirty());
  }

  // A vote side file that is not one, or whose arrays do not fit the grid:
  // the labels still show and edit, the status says why there is no review queue.
  void a_malformed_vote_side_file_is_reported_and_the_labels_still_show() {
    const QString garbage = fresh_labels(), short_arrays = fresh_labels();
    write_bytes(path(garbage, "000000_vote.npz"), "PK not a zip");
    const std::vector<float> three{0.1f, 0.2f, 0.3f};
    write_npz(path(short_arrays, "000000_vote.npz"), {{"confidence", make_npy("<f4", {3}, three)},
                                                      {"nearest_distance", make_npy("<f4", {3}, three)}});
    for (const QString& labels : {garbage, short_arrays}) {
      MainWindow window;
      open(window, labels);
      QVERIFY(window.shown_grid() && window.shown_grid()->occupied_count() > 0);
      QVERIFY2(window.status_text().contains("000000_vote.npz"), qPrintable(window.status_text()));
      window.set_review_threshold(0.99);
      QCOMPARE(window.review_queue_size(), size_t(0));
      QVERIFY(paint_a_stroke(window));
      QVERIFY(window.isWindowModified());
    }
  }

  // A grid file that is not a grid: its scan shows nothing and says why; an
  // action on it fails with a message; the other scans show and edit.
  void a_malformed_grid_file_is_reported_and_the_studio_goes_on() {
    const QString labels = fresh_labels();
    write_bytes(path(labels, "000001.npy"), "\x93NUMPY garbage");
    MainWindow window;
    open(window, labels);
    window.show_scan(1);
    QVERIFY(!window.shown_grid());
    QVERIFY2(window.status_text().contains("000001.npy"), qPrintable(window.status_text()));
    keep_screenshot(window, "grid-malformed");
    window.set_clip_box(std::pair{VoxelIndex{0, 0, 0}, VoxelIndex{99, 99, 39}});
    window.actions().find("edit.box_relabel")->trigger();  // the slot's error is caught and said
    QVERIFY2(window.status_text().contains("000001.npy"), qPrintable(window.status_text()));
    window.set_clip_box(std::nullopt);
    // A scan that sorts after the damaged one, edited past the journal tick and
    // saved: every pass over the edited scans walks past scan 1 (issue 34, fault 1).
    window.show_scan(2);
    window.scene_view()->grab_frame();
    QVERIFY(window.shown_grid() && window.shown_grid()->occupied_count() > 0);
    QVERIFY(paint_a_stroke(window));
    QVERIFY(window.isWindowModified());
    QVERIFY(QTest::qWaitFor([&] { return fs::exists(journal_path(labels.toStdString(), 2)); }, 10000));
    QVERIFY(window.save_labels());
    QVERIFY(grid_on_disk(path(labels, "000002.npy")) == window.editor().grid(2));
    QCOMPARE(read_bytes(path(labels, "000001.npy")), std::string("\x93NUMPY garbage"));
  }

  // Quit with unsaved edits asks; Cancel keeps the window and the edits,
  // Save writes them and closes.
  void quitting_with_unsaved_edits_asks_first() {
    const QString labels = fresh_labels();
    auto* window = new MainWindow;
    open(*window, labels);
    QVERIFY(paint_a_stroke(*window));
    const OccupancyGrid painted = window->editor().grid(0);
    ModalAnswers answers;
    answers.next(QMessageBox::Cancel);
    QTest::keyClick(window, Qt::Key_Q, Qt::ControlModifier);
    QCOMPARE(answers.asked, 1);
    QVERIFY(answers.texts.front().contains("unsaved"));
    QVERIFY(window->isVisible() && window->isWindowModified() && window->editor().grid(0) == painted);
    answers.next(QMessageBox::Save);
    QVERIFY(window->close());
    QCOMPARE(answers.asked, 2);
    QVERIFY(!window->isVisible());
    QVERIFY(grid_on_disk(path(labels, "000000.npy")) == painted);
    delete window;
  }

  // Without a person to ask (batch, scripts), opening over unsaved edits is refused, never dropped.
  void opening_over_unsaved_edits_without_a_prompt_is_refused() {
    MainWindow window;
    open(window, fresh_labels());
    QVERIFY(paint_a_stroke(window));
    const OccupancyGrid painted = window.editor().grid(0);
    const auto error = window.open_labels(fresh_labels(), false);
    QVERIFY(error && error->contains("unsaved"));
    QVERIFY(window.editor().grid(0) == painted && window.isWindowModified());
  }

  // Done / skipped marks of the review queue survive a restart.
  void review_progress_survives_a_restart() {
    const QString labels = fresh_labels();
    size_t queued = 0;
    {
      MainWindow window;
      open(window, labels);
      window.set_review_threshold(0.7);
      queued = window.review_queue_size();
      QVERIFY(queued > 3);
      QTest::keyClick(&window, Qt::Key_BracketRight);  // lands on the first: skipped
      QTest::keyClick(&window, Qt::Key_BracketRight);  // the second: skipped
      QTest::keyClick(&window, Qt::Key_Return);        // the second done, on to the third: skipped
      QCOMPARE(window.review().done_count(), size_t(1));
      QCOMPARE(window.review().skipped_count(), size_t(2));
    }
    MainWindow window;
    open(window, labels);
    window.set_review_threshold(0.7);
    QCOMPARE(window.review_queue_size(), queued);
    QCOMPARE(window.review().done_count(), size_t(1));
    QCOMPARE(window.review().skipped_count(), size_t(2));
    QVERIFY(!window.open_labels(fresh_labels(), false));  // another folder has its own (none yet)
    QCOMPARE(window.review().reviewed_count(), size_t(0));
  }

  // The undo history of saved edits comes back with the folder; not when the
  // saved grid changed behind the studio's back.
  void undo_history_survives_a_restart() {
    const QString labels = fresh_labels();
    const OccupancyGrid original = grid_on_disk(path(labels, "000000.npy"));
    OccupancyGrid painted;
    {
      MainWindow window;
      open(window, labels);
      QVERIFY(paint_a_stroke(window));
      painted = window.editor().grid(0);
      QVERIFY(window.save_labels());
    }
    {
      MainWindow window;
      open(window, labels);
      QCOMPARE(window.editor().undo_stack()->count(), 1);
      QVERIFY(window.status_text().contains("undo history restored"));
      QVERIFY(!window.isWindowModified());
      QTest::keyClick(&window, Qt::Key_Z, Qt::ControlModifier);
      QVERIFY(window.editor().grid(0) == original);
      QVERIFY(window.isWindowModified());
      QTest::keyClick(&window, Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);
      QVERIFY(window.editor().grid(0) == painted && !window.isWindowModified());
    }
    write_occupancy(path(labels, "000000.npy"), original, OccupancyFormat::WildOcc, GridSpec::paper_default(),
                    Ontology::default_ontology());  // regenerated behind the studio's back
    MainWindow window;
    open(window, labels);
    QCOMPARE(window.editor().undo_stack()->count(), 0);
    QVERIFY2(window.status_text().contains("not restored"), qPrintable(window.status_text()));
  }

  // Help › Shortcuts lists every declared action — submenus' tools and
  // classes included — with its keys; a user's override re-keys an action.
  void f1_lists_every_action_and_shortcuts_can_be_rekeyed() {
    QSettings().setValue("shortcuts/view.reset_camera", "Ctrl+Alt+R");
    MainWindow window;
    QSettings().remove("shortcuts/view.reset_camera");
    const QString table = window.shortcuts_text();
    const auto ids = window.actions().ids();
    QVERIFY(ids.size() > 50);
    for (const QString& id : ids) {
      QAction* a = window.actions().find(id);
      QVERIFY2(table.contains(a->text().remove('&').toHtmlEscaped()), qPrintable(id));
      for (const QKeySequence& k : a->shortcuts())
        QVERIFY2(table.contains(k.toString(QKeySequence::NativeText).toHtmlEscaped()), qPrintable(id));
    }
    for (const char* expected : {"Paint brush", "Flood fill", "grass", "Next uncertain voxel"})
      QVERIFY2(table.contains(expected), expected);
    QCOMPARE(window.actions().find("view.reset_camera")->shortcut(), QKeySequence("Ctrl+Alt+R"));
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QApplication::setActiveWindow(&window);
    QTest::keyClick(&window, Qt::Key_F1);  // the window the user gets: every row, scrollable
    auto* dialog = window.findChild<QDialog*>("shortcuts");
    QVERIFY(dialog && dialog->isVisible());
    auto* shown = dialog->findChild<QTextBrowser*>();
    QVERIFY(shown && shown->toPlainText().contains("Accept prediction brush") &&
            shown->toPlainText().contains("Eyedropper"));
    dialog->grab().save(QString(WILDOCC_SCREENSHOT_DIR) + "/shortcuts.png");
    QVERIFY(table.contains(QKeySequence("Ctrl+Alt+R").toString(QKeySequence::NativeText)));
  }
};

int main(int argc, char** argv) {
  wildocc::test::hold_lock_if_asked(argc, argv);  // labels_held_by_another_process_open_read_only's other process
  QApplication app(argc, argv);
  TestStudioFaults test;
  return QTest::qExec(&test, argc, argv);
}
#include "test_studio_faults.moc"
