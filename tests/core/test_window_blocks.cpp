// How a sequence is cut into windows (core/pipeline/window_blocks.h): a
// remainder shorter than half a window joins the block before it (issue 35,
// item 4); RELLIS-3D's sequence lengths at 400-scan windows as the example.
#include <QtTest/QtTest>

#include "core/pipeline/window_blocks.h"

using namespace wildocc;

namespace {
std::vector<size_t> sizes(size_t scans, size_t window) {
  std::vector<size_t> out;
  for (const WindowBlock& b : window_blocks(scans, window)) out.push_back(b.last - b.first);
  return out;
}
}  // namespace

class TestWindowBlocks : public QObject {
  Q_OBJECT
 private slots:
  void a_short_remainder_joins_the_block_before_it() {
    QCOMPARE(sizes(2047, 400), (std::vector<size_t>{400, 400, 400, 400, 447}));  // was …, 400, 47
    QCOMPARE(sizes(2059, 400), (std::vector<size_t>{400, 400, 400, 400, 459}));  // was …, 400, 59
    QCOMPARE(sizes(2319, 400), (std::vector<size_t>{400, 400, 400, 400, 400, 319}));  // 319: kept its own
    QCOMPARE(sizes(1000, 400), (std::vector<size_t>{400, 400, 200}));  // exactly half: its own
    QCOMPARE(sizes(1199, 400), (std::vector<size_t>{400, 400, 399}));
    QCOMPARE(sizes(150, 400), (std::vector<size_t>{150}));  // shorter than a window: one
    QCOMPARE(sizes(0, 400), (std::vector<size_t>{}));
    QCOMPARE(sizes(5, 4), (std::vector<size_t>{5}));
  }

  void every_scan_has_the_block_that_holds_it() {
    for (size_t scans : {1u, 5u, 230u, 2047u})
      for (size_t scan = 0; scan < scans; ++scan) {
        const WindowBlock b = window_block_of(scans, 100, scan);
        QVERIFY(b.first <= scan && scan < b.last);
      }
    QCOMPARE(window_block_of(230, 100, 229).first, size_t(100));
    QCOMPARE(window_block_of(230, 100, 229).last, size_t(230));
  }
};

QTEST_GUILESS_MAIN(TestWindowBlocks)
#include "test_window_blocks.moc"
