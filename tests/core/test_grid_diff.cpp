// The compare view's difference of two grids.
#include <QtTest/QtTest>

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
};

QTEST_APPLESS_MAIN(TestGridDiff)
#include "test_grid_diff.moc"
