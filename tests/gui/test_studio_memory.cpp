// The studio's memory follows what is edited and unsaved, not how many scans
// were viewed (issue 38): stepping through a sequence leaves the label editor
// holding at most its setting's few scans; a scan edited stays until saved,
// then goes like any other; undo still reaches an edit of a scan released
// long ago, which reads back from its files.
#include <QtTest/QtTest>
#include <QSettings>
#include <QStandardPaths>
#include <filesystem>

#include "app/studio/label_editor.h"
#include "app/studio/main_window.h"
#include "core/rellis/sequence.h"
#include "tests/support/test_support.h"

using namespace wildocc;
namespace fs = std::filesystem;


class TestStudioMemory : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;
  QString sequence_, labels_;
  static constexpr int kScans = 48;
  static constexpr int kKept = 6;

 private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);
    QSettings().clear();
    QSettings().setValue("studio/edited_scans_kept", kKept);
    const fs::path seq = test::synthesize_plot(tmp_.path().toStdString(), kScans, 0, 0);
    sequence_ = QString::fromStdString(seq.string());
    // Labels: the synthetic truth of each scan, in the pipeline's format.
    const fs::path labels = test::labels_from_truth(seq, fs::path(tmp_.path().toStdString()) / "labels");
    labels_ = QString::fromStdString(labels.string());
  }

  void stepping_through_a_sequence_holds_only_the_last_few_scans() {
    MainWindow window;
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QVERIFY(!window.open_sequence(sequence_, false));
    QVERIFY(!window.open_labels(labels_, false));
    window.show_scan(0);
    QApplication::processEvents();
    const double start = test::resident_mb();
    size_t most = 0;
    for (int s = 1; s < kScans; ++s) {
      window.show_scan(s);
      QApplication::processEvents();
      most = std::max(most, window.editor().held_scans());
    }
    qInfo("RSS %.0f MB at the first scan, %.0f MB after %d; the editor held at most %zu scans", start, test::resident_mb(), kScans, most);
    QVERIFY2(most <= size_t(kKept), qPrintable(QString("held %1 scans").arg(most)));

    // An edit keeps its scan, however far the user steps away; saved, it goes.
    window.show_scan(3);
    window.set_clip_box(std::make_pair(VoxelIndex{10, 10, 0}, VoxelIndex{30, 30, 39}));
    QVERIFY(window.edit_box(true));
    const OccupancyGrid edited = window.editor().grid(3);
    for (int s = 4; s < kScans; ++s) window.show_scan(s);
    QCOMPARE(window.editor().dirty_scans(), std::vector<size_t>{3});
    QVERIFY(window.editor().held_scans() <= size_t(kKept) + 1);
    QVERIFY(window.save_labels());
    for (int s = 4; s < kScans; ++s) window.show_scan(s);
    QVERIFY(window.editor().held_scans() <= size_t(kKept));
    // Undo reaches the released scan: read back (the saved, edited grid), the edit reverted.
    window.editor().undo();
    QCOMPARE(window.editor().dirty_scans(), std::vector<size_t>{3});
    QVERIFY(window.editor().grid(3) != edited);
    window.editor().redo();
    QVERIFY(window.editor().grid(3) == edited);
  }
};

QTEST_MAIN(TestStudioMemory)
#include "test_studio_memory.moc"
