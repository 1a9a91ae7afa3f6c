// Unlabelled returns (issue 35, item 1): the synthetic world leaves a share of
// its returns void where real labellers do, and the pipeline treats returns
// of an ignore class as GtConfig::unlabelled_points says; the metrics keep
// count of the ground truth's 255 voxels.
#include <QtTest/QtTest>

#include <cmath>

#include "core/common/error.h"
#include "core/common/progress.h"
#include "core/grid/occupancy_grid.h"
#include "core/metrics/confusion.h"
#include "core/ontology/ontology.h"
#include "core/pipeline/aggregate.h"
#include "core/pipeline/vote.h"
#include "core/rellis/sequence.h"
#include "core/rellis/sequence_writer.h"
#include "core/synth/synth_sequence.h"
#include "tests/support/cloud_along_x.h"
#include "tests/support/test_support.h"

using namespace wildocc;
using test::cloud_along_x;
namespace fs = std::filesystem;

namespace {
synth::SynthConfig plot(double void_share) {
  synth::SynthConfig c = synth::SynthConfig::preset("plot");
  c.scans = 3;
  c.image_every = 0;
  c.write_truth = false;
  c.lidar.columns = 1024;
  c.lidar.void_share = void_share;
  return c;
}

}  // namespace

class TestUnlabelledReturns : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;
  SilentProgress quiet_;
  fs::path path(const std::string& name) { return fs::path(tmp_.path().toStdString()) / name; }
  const Ontology& ontology() { return Ontology::default_ontology(); }

 private slots:
  // The share asked for, more of it far than near, and nothing else of the
  // world changed: the same returns, the same label on every labelled one.
  void synth_leaves_the_share_unlabelled_far_more_than_near() {
    synth::synthesize(path("void"), plot(0.19), ontology(), quiet_);
    synth::synthesize(path("none"), plot(0), ontology(), quiet_);
    const Sequence with = Sequence::open(path("void") / "00000"), without = Sequence::open(path("none") / "00000");
    size_t returns = 0, unlabelled = 0, near = 0, near_void = 0, far = 0, far_void = 0;
    for (size_t i = 0; i < with.size(); ++i) {
      const Scan a = with.load_scan(i), b = without.load_scan(i);
      QCOMPARE(a.points.size(), b.points.size());
      for (size_t p = 0; p < a.points.size(); ++p) {
        QCOMPARE(a.points[p].x, b.points[p].x);
        QVERIFY(b.labels[p] != 0);  // no void without the setting
        ++returns;
        const double range = std::hypot(a.points[p].x, a.points[p].y, a.points[p].z);
        const bool is_void = a.labels[p] == 0;
        unlabelled += is_void;
        if (!is_void) QCOMPARE(a.labels[p], b.labels[p]);
        if (range < 10) ++near, near_void += is_void;
        if (range > 30) ++far, far_void += is_void;
      }
    }
    const double share = double(unlabelled) / double(returns);
    const double near_share = double(near_void) / double(near), far_share = double(far_void) / double(far);
    qInfo("void: %.3f of %zu returns; %.3f under 10 m, %.3f beyond 30 m", share, returns, near_share, far_share);
    QVERIFY(std::abs(share - 0.19) < 0.01);
    QVERIFY(far_share > 2.5 * near_share);
  }

  // geometry (and drop, which never lets them in): void points do not vote.
  // vote: they vote as ignore, and a voxel they win is written 255.
  void voting_unlabelled_points_writes_ignore_where_they_win() {
    // Around voxel centre (0.1, 0.1, 0.1): 3 void points nearest, then 2 trees.
    const AggregatedCloud cloud = cloud_along_x({{0.11f, 0}, {0.12f, 0}, {0.13f, 7}, {0.15f, 4}, {0.16f, 4}});
    const GridSpec g = GridSpec::from_range({-2, -2, -1, 2, 2, 1}, 0.2);
    std::vector<uint8_t> occupied(g.voxel_count(), 0);
    occupied[g.linear_index(10, 10, 5)] = 1;
    const LabelledPoints skipping(cloud, ontology());
    QCOMPARE(skipping.size(), size_t(2));
    QCOMPARE(int(vote_labels(skipping, occupied, Eigen::Isometry3d::Identity(), g, VoteMode::Knn, 5).labels[0]), 2);  // tree
    const LabelledPoints voting(cloud, ontology(), true);
    QCOMPARE(voting.size(), size_t(5));
    const VoteResult r = vote_labels(voting, occupied, Eigen::Isometry3d::Identity(), g, VoteMode::Knn, 5);
    QCOMPARE(int(r.labels[0]), int(kIgnore));
    QCOMPARE(r.confidence[0], 0.6f);
    // Outvoted, they leave the labelled class.
    const AggregatedCloud fewer = cloud_along_x({{0.11f, 0}, {0.15f, 4}, {0.16f, 4}});
    QCOMPARE(int(vote_labels(LabelledPoints(fewer, ontology(), true), occupied, Eigen::Isometry3d::Identity(), g, VoteMode::Knn, 3)
                     .labels[0]),
             2);
  }

  void dropping_unlabelled_returns_leaves_them_out_of_the_window() {
    const fs::path root = path("agg");
    SequenceWriter writer(root);
    const std::vector<LidarPoint> records = {{5, 0, -1, 0.01f}, {6, 1, -1, 0.01f}, {-7, 2, 0, 0.01f}, {-8, 2, 3, 0.01f}};
    writer.write_scan(0, records, {3, 0, 19, 7});  // grass, void, bush, sky
    writer.write_poses({Eigen::Isometry3d::Identity()});
    GtConfig c;  // the default drops them: it scored best (docs/ground-truth-pipeline.md)
    c.grid = GridSpec::from_range({-10, -10, -3, 10, 10, 4}, 0.2);
    const Sequence seq = Sequence::open(root);
    const AggregatedCloud dropped = aggregate_window(seq, 0, 1, c, quiet_);
    QCOMPARE(dropped.labels, (std::vector<uint16_t>{3, 19}));
    QCOMPARE(dropped.unlabelled_points, size_t(2));  // counted all the same
    c.unlabelled_points = "geometry";
    QCOMPARE(aggregate_window(seq, 0, 1, c, quiet_).labels, (std::vector<uint16_t>{3, 0, 19, 7}));
    c.unlabelled_points = "ignore";
    try {
      c.check();
      QFAIL("unlabelled_points: ignore was accepted");
    } catch (const Error& e) {
      QVERIFY(std::string(e.what()).find("unlabelled_points must be geometry, drop or vote") != std::string::npos);
    }
  }

  // A 255 of the ground truth is counted empty by geometry IoU, as a model's
  // would be; kept beside so ground truth can be scored as "occupied, class unknown".
  void the_metrics_count_the_voxels_written_ignore() {
    const GridSpec g = GridSpec::from_range({0, 0, 0, 0.8, 0.2, 0.2}, 0.2);  // 4 voxels
    OccupancyGrid truth(g.dims), generated(g.dims);
    truth.labels() = {1, 1, 0, 2};
    generated.labels() = {1, kIgnore, kIgnore, 0};
    ConfusionMatrix m;
    m.add(truth, generated);
    QCOMPARE(m.predicted_ignore(1), uint64_t(1));
    QCOMPARE(m.predicted_ignore(0), uint64_t(1));
    QCOMPARE(m.at(1, 0), uint64_t(1));  // counted empty
    QCOMPARE(m.geometry_iou(), 1.0 / 3.0);                 // tp 1, fn 2
    QCOMPARE(m.geometry_iou_ignore_occupied(), 2.0 / 4.0);  // tp 2, fp 1, fn 1
    QCOMPARE(m.ignore_share_of_occupied(), 1.0 / 3.0);
    ConfusionMatrix twice = m;
    twice.merge(m);
    QCOMPARE(twice.predicted_ignore(1), uint64_t(2));
    twice.unmerge(m);
    QCOMPARE(twice.geometry_iou_ignore_occupied(), m.geometry_iou_ignore_occupied());
  }
};

QTEST_GUILESS_MAIN(TestUnlabelledReturns)
#include "test_unlabelled_returns.moc"
