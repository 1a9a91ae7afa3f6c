// A review campaign through the real window (issue 39): Ctrl+Return accepts
// the shown scan, Ctrl+Backspace asks why and rejects it with the comment
// typed, Ctrl+Right goes to the next scan nobody reviewed, a sample keeps the
// steps to its scans; the verdicts are in review.json and in the report
// `wildocc review report` writes, and a second window reads them back.
#include <QtTest/QtTest>
#include <QApplication>
#include <QInputDialog>
#include <QLineEdit>
#include <QListWidget>
#include <QSettings>
#include <QStandardPaths>
#include <QTimer>
#include <filesystem>

#include "app/studio/main_window.h"
#include "core/editing/review_campaign.h"
#include "core/editing/review_progress.h"
#include "core/rellis/layout.h"
#include "core/rellis/sequence.h"
#include "tests/support/test_support.h"

using namespace wildocc;
namespace fs = std::filesystem;

class TestReviewCampaign : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;
  QString sequence_, labels_;
  static constexpr int kScans = 12;

  // Types `text` into the next modal input dialog and presses Return (or Escape).
  static void answer_dialog(const QString& text, bool confirm = true) {
    QTimer::singleShot(200, [text, confirm] {
      auto* dialog = qobject_cast<QInputDialog*>(QApplication::activeModalWidget());
      if (!dialog) return;
      auto* edit = dialog->findChild<QLineEdit*>();
      if (edit) QTest::keyClicks(edit, text);
      QTest::keyClick(dialog, confirm ? Qt::Key_Return : Qt::Key_Escape);
    });
  }

 private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);
    QSettings().clear();
    qputenv("WILDOCC_USER", "ana");
    const fs::path seq = test::synthesize_plot(tmp_.path().toStdString(), kScans, 0, 0);
    sequence_ = QString::fromStdString(seq.string());
    const fs::path labels = test::labels_from_truth(seq, fs::path(tmp_.path().toStdString()) / "labels");
    labels_ = QString::fromStdString(labels.string());
  }

  void accepts_rejects_and_steps_to_the_next_unreviewed_scan() {
    const fs::path labels = labels_.toStdString();
    {
      MainWindow window;
      window.show();
      QApplication::setActiveWindow(&window);
      QVERIFY(QTest::qWaitForWindowExposed(&window));
      QVERIFY(!window.open_sequence(sequence_, false));
      QVERIFY(!window.open_labels(labels_, false));
      window.show_scan(0);
      QTest::keyClick(&window, Qt::Key_Return, Qt::ControlModifier);  // accept scan 0
      QTest::keyClick(&window, Qt::Key_Right, Qt::ControlModifier);   // next unreviewed: 1
      QCOMPARE(window.current_scan(), 1);
      answer_dialog("trees cut off at the top");
      QTest::keyClick(&window, Qt::Key_Backspace, Qt::ControlModifier);  // reject scan 1, the comment typed
      QTRY_VERIFY(window.scan_list()->item(1)->toolTip().contains("trees cut off"));
      QApplication::setActiveWindow(&window);
      answer_dialog("never mind", false);
      window.show_scan(2);
      QTest::keyClick(&window, Qt::Key_Backspace, Qt::ControlModifier);  // Esc: not rejected
      QTest::qWait(400);
      QApplication::setActiveWindow(&window);  // the dialog gone, shortcuts go to the window again
      QCOMPARE(window.current_scan(), 2);
      QVERIFY(window.scan_list()->item(1)->toolTip().startsWith("rejected by ana"));
      QVERIFY(window.scan_list()->item(0)->toolTip().startsWith("accepted by ana"));
      QVERIFY(window.scan_list()->item(2)->toolTip().isEmpty());
      window.show_scan(0);
      QTest::keyClick(&window, Qt::Key_Right, Qt::ControlModifier);  // skips 0 and 1
      QCOMPARE(window.current_scan(), 2);
      // A sample of a quarter of the scans: the next unreviewed keeps to it.
      QVERIFY(window.set_review_sample(25, 7));
      const std::vector<std::string> sample = review_sample(labels_folder_stems(labels), 25, 7);
      QCOMPARE(sample.size(), size_t(3));
      for (int n = 0; n < 2; ++n) {
        QTest::keyClick(&window, Qt::Key_Return, Qt::ControlModifier);
        QTest::keyClick(&window, Qt::Key_Right, Qt::ControlModifier);
      }
      QTest::keyClick(&window, Qt::Key_Return, Qt::ControlModifier);
      const auto hidden_rows = [&] {
        int hidden = 0;
        for (int row = 0; row < window.scan_list()->count(); ++row) hidden += window.scan_list()->item(row)->isHidden();
        return hidden;
      };
      QCOMPARE(hidden_rows(), kScans - 3);
      // Scans › Show › Rejected: of the sample, none is rejected; without a sample, scan 1.
      window.set_review_filter(MainWindow::ReviewFilter::Rejected);
      QCOMPARE(hidden_rows(), kScans);
      QVERIFY(window.open_labels(labels_, false) == std::nullopt);  // reopened: the sample is gone
      window.set_review_filter(MainWindow::ReviewFilter::Rejected);
      QCOMPARE(hidden_rows(), kScans - 1);
      QVERIFY(!window.scan_list()->item(1)->isHidden());
    }
    // On disk: the verdicts, read back by core and in the report.
    const ReviewProgress progress = read_review_progress(review_progress_path(labels));
    const Sequence seq = Sequence::open(sequence_.toStdString());
    QCOMPARE(progress.verdict(seq.frame(0)).status, ScanStatus::Accepted);
    QCOMPARE(progress.verdict(seq.frame(1)).status, ScanStatus::Rejected);
    QCOMPARE(progress.verdict(seq.frame(1)).comment, std::string("trees cut off at the top"));
    QCOMPARE(progress.verdict(seq.frame(1)).user, std::string("ana"));
    for (const std::string& stem : review_sample(labels_folder_stems(labels), 25, 7))
      QCOMPARE(progress.verdict(static_cast<uint32_t>(std::stoul(stem))).status, ScanStatus::Accepted);
    const std::string csv = review_report_csv(review_rows(labels));
    QVERIFY(csv.find(layout::frame_name(seq.frame(1)) + ",rejected,ana,") != std::string::npos);
    QVERIFY(csv.find(",trees cut off at the top,") != std::string::npos);
    QVERIFY(review_summary(review_rows(labels)).find("rejected") != std::string::npos);
  }

  // Active time: the gaps between actions on the shown scan, a pause over a
  // minute left out, written when the scan changes; the report sums it.
  void records_the_active_time_spent_on_each_scan() {
    const fs::path labels = labels_.toStdString();
    const Sequence seq = Sequence::open(sequence_.toStdString());
    const double before = read_review_progress(review_progress_path(labels)).seconds(seq.frame(5));
    {
      MainWindow window;
      window.show();
      QVERIFY(QTest::qWaitForWindowExposed(&window));
      QVERIFY(!window.open_sequence(sequence_, false));
      QVERIFY(!window.open_labels(labels_, false));
      window.show_scan(5);
      for (const qint64 t : {1000, 11000, 21000, 201000, 206000}) window.record_activity(t);  // 10 + 10 + (180: away) + 5
      window.show_scan(6);
    }
    const double after = read_review_progress(review_progress_path(labels)).seconds(seq.frame(5));
    QCOMPARE(after - before, 25.0);
    const std::string csv = review_report_csv(review_rows(labels));
    QVERIFY(review_summary(review_rows(labels)).find(" h spent") != std::string::npos);
    QVERIFY2(csv.find(layout::frame_name(seq.frame(5)) + ",unreviewed,,,," + "25.0,") != std::string::npos, csv.c_str());
  }
};

QTEST_MAIN(TestReviewCampaign)
#include "test_review_campaign.moc"
