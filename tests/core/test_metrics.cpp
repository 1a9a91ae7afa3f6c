// Metrics (SPEC section 5), the tables' seed spread, and eval's sums over a
// folder of generated grids against the synthetic truth.
#include <QtTest/QtTest>
#include <cmath>
#include <nlohmann/json.hpp>
#include <tbb/global_control.h>

#include "core/common/progress.h"
#include "core/formats/occupancy_io.h"
#include "core/metrics/confusion.h"
#include "core/metrics/evaluate.h"
#include "core/metrics/seed_spread.h"
#include "core/ontology/ontology.h"
#include "core/pipeline/generate.h"
#include "core/rellis/layout.h"
#include "core/rellis/sequence.h"
#include "tests/support/test_support.h"

using namespace wildocc;
namespace fs = std::filesystem;

class TestMetrics : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;
  SilentProgress quiet_;
  fs::path seq_;
  fs::path path(const std::string& name) { return fs::path(tmp_.path().toStdString()) / name; }
  const Ontology& ontology() { return Ontology::default_ontology(); }

 private slots:
  // A 6-scan plot and its generated grids (coarse depths: the sums matter here).
  void initTestCase() {
    seq_ = test::synthesize_plot(path("world"), 6);
    GtConfig c = GtConfig::paper_depths();
    c.depth_ground = 6;
    c.depth_non_ground = 6;
    generate_ground_truth(Sequence::open(seq_), path("gt"), c, quiet_);
  }

  // The tables' "mean ± spread" over seeds: the sample standard deviation.
  void seed_rows_give_mean_and_sample_spread() {
    const SeedSpread s = seed_spread({0.677, 0.715, 0.730});
    QVERIFY(std::abs(s.mean - 0.707333) < 1e-6);
    QVERIFY(std::abs(s.spread - 0.0273191) < 1e-6);  // numpy: std(ddof=1) 0.027319101986
    QCOMPARE(format_spread(s, 100), std::string("70.73 ± 2.73"));
    QCOMPARE(format_spread(seed_spread({0.5853}), 100), std::string("58.53"));
    QVERIFY(exceeds_spread(s, seed_spread({0.5853})));
    QVERIFY(!exceeds_spread(s, seed_spread({0.68, 0.70, 0.72})));
    QVERIFY(!exceeds_spread(seed_spread({0.5853}), seed_spread({0.5853 + 1e-15})));
  }

  void metrics_follow_spec_section_5() {
    ConfusionMatrix m;
    m.add(1, 1, 8);   // grass right
    m.add(1, 2, 2);   // grass called tree
    m.add(0, 1, 2);   // empty called grass
    m.add(2, 0, 4);   // tree missed
    m.add(2, 2, 4);   // tree right
    m.add(0, 0, 80);  // empty right
    QVERIFY(std::abs(m.geometry_iou() - 14.0 / 20.0) < 1e-12);  // TP 14, FP 2, FN 4
    QVERIFY(std::abs(m.class_iou(1) - 8.0 / (10 + 10 - 8)) < 1e-12);
    QVERIFY(std::abs(m.class_iou(2) - 4.0 / (8 + 6 - 4)) < 1e-12);
    QVERIFY(std::isnan(m.class_iou(5)));
    QVERIFY(std::abs(m.miou({1, 2, 5}) - (8.0 / 12 + 0.4) / 2) < 1e-12);
    OccupancyGrid t({2, 1, 1}), p({2, 1, 1});
    t.set(0, 0, 0, 255);
    p.set(0, 0, 0, 1);
    ConfusionMatrix ignored;
    ignored.add(t, p);
    QCOMPARE(ignored.total(), uint64_t(1));  // the ignored voxel is dropped
  }

  // The mIoU is a NaN-mean over the evaluated classes present in the truth or
  // the prediction (SPEC section 5 does not say): a class in neither leaves
  // the mean, and the table and JSON say over how many it was taken.
  void a_miou_over_fewer_classes_says_over_how_many() {
    ConfusionMatrix m;
    m.add(1, 1, 8);
    m.add(2, 2, 4);
    m.add(2, 1, 4);  // tree called grass
    m.add(0, 0, 80);
    const std::vector<uint8_t> evaluated = ontology().evaluated_ids();
    QCOMPARE(evaluated.size(), size_t(7));
    QCOMPARE(m.miou_class_count(evaluated), size_t(2));
    QVERIFY(std::abs(m.miou(evaluated) - (8.0 / 12 + 4.0 / 8) / 2) < 1e-12);  // not over 7
    m.add(0, 6, 1);                                                              // a barrier predicted, none true: IoU 0, counted
    QCOMPARE(m.miou_class_count(evaluated), size_t(3));
    EvalResult r;
    r.matrix = m;
    const std::string table = format_eval_table(r, ontology());
    QVERIFY2(table.find("(over 3 of the 7 evaluated classes)") != std::string::npos, table.c_str());
    QCOMPARE(nlohmann::json::parse(eval_json(r, ontology())).at("miou_classes").get<size_t>(), size_t(3));
    for (uint8_t c : evaluated) r.matrix.add(c, c, 1);
    QVERIFY(format_eval_table(r, ontology()).find("evaluated classes") == std::string::npos);  // all there: no note
    QCOMPARE(nlohmann::json::parse(eval_json(r, ontology())).at("miou_classes").get<size_t>(), size_t(7));
  }

  // eval reads and counts scans several at a time (issue 16): its sums equal
  // one scan after another, on one thread and on all.
  void eval_sums_every_scan_once_whatever_the_threads() {
    const GridSpec grid;
    ConfusionMatrix expected;
    for (uint32_t frame = 0; frame < 6; ++frame) {
      const std::string stem = layout::frame_name(frame);
      const OccupancyGrid truth = read_occupancy(seq_ / "wildocc_truth" / (stem + ".npz"), OccupancyFormat::Occ3D, grid, ontology());
      const OccupancyGrid pred = read_occupancy(path("gt") / (stem + ".npy"), OccupancyFormat::WildOcc, grid, ontology());
      expected.add(truth, pred);
    }
    QVERIFY(expected.total() > 0);
    for (size_t threads : {size_t{1}, size_t{4}}) {
      const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
      const EvalResult r = evaluate_folders(seq_ / "wildocc_truth", path("gt"), EvalOptions{}, ontology(), quiet_);
      QCOMPARE(r.scans, size_t(6));
      QCOMPARE(r.voxels, expected.total());
      for (int t = 0; t < 256; ++t)
        for (int p = 0; p < 256; ++p)
          if (r.matrix.at(uint8_t(t), uint8_t(p)) != expected.at(uint8_t(t), uint8_t(p)))
            QFAIL(qPrintable(QString("cell %1, %2 differs on %3 threads").arg(t).arg(p).arg(threads)));
    }
  }

};

QTEST_GUILESS_MAIN(TestMetrics)
#include "test_metrics.moc"
