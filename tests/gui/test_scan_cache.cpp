// The studio's scan cache: what it hands out is what the sequence reads,
// a read ahead is taken from the background, the oldest scans are dropped,
// and another sequence replaces everything. No display needed.
#include <QtTest/QtTest>

#include "app/studio/session/scan_cache.h"
#include "core/rellis/sequence.h"
#include "tests/support/test_support.h"

using namespace wildocc;

class TestScanCache : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;
  std::filesystem::path sequence_;

 private slots:
  void initTestCase() { sequence_ = test::synthesize_plot(tmp_.path().toStdString(), 8, 160, 96); }

  void hands_out_what_the_sequence_reads() {
    const Sequence seq = Sequence::open(sequence_);
    ScanCache cache(3);
    cache.reset(seq);
    const auto data = cache.get(2);
    const Scan direct = seq.load_scan(2);
    QVERIFY(data->error.isEmpty());
    QCOMPARE(data->scan.points.size(), direct.points.size());
    QVERIFY(data->scan.labels == direct.labels);
    QCOMPARE(data->scan.points.back().x, direct.points.back().x);
    QCOMPARE(data->image.size(), QImage(data->image_path).size());
    QVERIFY(!data->image.isNull());
    QCOMPARE(data->projected.size(), project_scan(direct, seq.calibration()).size());
    QVERIFY(!data->projected.empty());
  }

  void a_read_ahead_is_a_hit_and_the_oldest_scans_go() {
    const Sequence seq = Sequence::open(sequence_);
    ScanCache cache(3);
    cache.reset(seq);
    cache.get(0);
    cache.prefetch(1);
    cache.prefetch(7);
    QCOMPARE(cache.misses(), size_t(1));
    QCOMPARE(cache.get(1)->scan.points.size(), seq.load_scan(1).points.size());
    QCOMPARE(cache.get(7)->scan.points.size(), seq.load_scan(7).points.size());
    QCOMPARE(cache.hits(), size_t(2));
    QCOMPARE(cache.misses(), size_t(1));
    cache.get(4);  // a fourth scan: 0, the least recent, is dropped
    QCOMPARE(cache.misses(), size_t(2));
    cache.get(7);
    QCOMPARE(cache.hits(), size_t(3));
    cache.get(0);
    QCOMPARE(cache.misses(), size_t(3));
    QVERIFY(cache.get(99)->scan.points.empty());  // past the end: nothing, no throw
  }

  void another_sequence_replaces_everything() {
    const Sequence first = Sequence::open(sequence_);
    QTemporaryDir other_dir;
    const Sequence other = Sequence::open(test::synthesize_plot(other_dir.path().toStdString(), 3, 0, 0, 77));
    QVERIFY(first.load_scan(1).points.size() != other.load_scan(1).points.size());
    ScanCache cache;
    cache.reset(first);
    cache.prefetch(1);
    cache.reset(other);
    const auto data = cache.get(1);
    QCOMPARE(data->scan.points.size(), other.load_scan(1).points.size());
    QVERIFY(data->image_path.isEmpty());  // the other has no images
    QCOMPARE(cache.misses(), size_t(1));
  }
};

QTEST_GUILESS_MAIN(TestScanCache)
#include "test_scan_cache.moc"
