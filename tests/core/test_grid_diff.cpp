// The compare view's difference of two grids.
#include <QtTest/QtTest>

#include "core/metrics/error_causes.h"
#include "core/metrics/grid_diff.h"
#include "tests/support/test_support.h"

using namespace wildocc;

class TestGridDiff : public QObject {
  Q_OBJECT
 private slots:
  void classifies_every_voxel() {
    OccupancyGrid truth({5, 1, 1}), pred({5, 1, 1});
    truth.set(0, 0, 0, 1);
    pred.set(0, 0, 0, 1);  // same
    truth.set(1, 0, 0, 2);  // missing
    pred.set(2, 0, 0, 3);   // extra
    truth.set(3, 0, 0, 4);
    pred.set(3, 0, 0, 5);   // other class
    truth.set(4, 0, 0, 255);
    pred.set(4, 0, 0, 1);   // ignored in the truth: no difference
    DiffCounts counts;
    const OccupancyGrid d = diff_grids(truth, pred, &counts);
    QCOMPARE(d.labels(), (std::vector<uint8_t>{kDiffSame, kDiffMissing, kDiffExtra, kDiffOtherClass, kDiffNone}));
    QCOMPARE(counts.count[kDiffSame], size_t(1));
    QCOMPARE(counts.count[kDiffNone], size_t(0));
    QVERIFY_EXCEPTION_THROWN(diff_grids(truth, OccupancyGrid({4, 1, 1})), Error);
  }

  // eval --causes: each wrong voxel gets the one cause its truth, generated
  // label, observation and neighbours give; the table counts them per class.
  void attributes_every_wrong_voxel_to_one_cause() {
    OccupancyGrid truth({8, 1, 1}), generated({8, 1, 1});
    std::vector<uint8_t> seen(8, 1);
    truth.set(0, 0, 0, 1);
    generated.set(0, 0, 0, 1);  // right
    truth.set(1, 0, 0, 2);      // missing (seen)
    truth.set(2, 0, 0, 2);
    seen[2] = 0;                // unobservable
    generated.set(3, 0, 0, 3);  // extra beside the truth surface at 2
    generated.set(5, 0, 0, 6);  // extra away: no truth surface at 4 or 6
    truth.set(6, 0, 0, 255);
    generated.set(6, 0, 0, 1);  // ignored in the truth: no cause
    truth.set(7, 0, 0, 4);
    generated.set(7, 0, 0, 5);  // wrong class
    const std::vector<uint8_t> causes = error_cause_grid(truth, generated, seen);
    const auto c = [](ErrorCause e) { return static_cast<uint8_t>(e); };
    QCOMPARE(causes, (std::vector<uint8_t>{c(ErrorCause::kRight), c(ErrorCause::kMissing), c(ErrorCause::kUnobservable),
                                           c(ErrorCause::kExtraBeside), c(ErrorCause::kNone), c(ErrorCause::kExtraAway),
                                           c(ErrorCause::kNone), c(ErrorCause::kWrongClass)}));
    ErrorCauseTable table;
    table.add(truth, generated, seen);
    QCOMPARE(table.at(2, ErrorCause::kMissing), uint64_t(1));
    QCOMPARE(table.at(2, ErrorCause::kUnobservable), uint64_t(1));
    QCOMPARE(table.at(3, ErrorCause::kExtraBeside), uint64_t(1));  // the generated class
    QCOMPARE(table.at(6, ErrorCause::kExtraAway), uint64_t(1));
    QCOMPARE(table.at(4, ErrorCause::kWrongClass), uint64_t(1));   // the truth's class
    QCOMPARE(table.wrong(), uint64_t(5));
    std::vector<uint8_t> only(8, 0);
    only[1] = only[7] = 1;
    ErrorCauseTable masked;
    masked.add(truth, generated, seen, &only);
    QCOMPARE(masked.wrong(), uint64_t(2));
    QVERIFY_EXCEPTION_THROWN(error_cause_grid(truth, OccupancyGrid({4, 1, 1}), seen), Error);
    QVERIFY_EXCEPTION_THROWN(error_cause_grid(truth, generated, std::vector<uint8_t>(3, 1)), Error);
  }
};

QTEST_APPLESS_MAIN(TestGridDiff)
#include "test_grid_diff.moc"
