// Quality without a truth (issue 36, item 4): eval --lidar scores a labels
// folder against the sequence's own returns and rays — surface recall, free-
// space violation and their harmonic mean — and generate --hold-out-every
// keeps scans out of the aggregation for it.
#include <QtTest/QtTest>

#include <nlohmann/json.hpp>

#include "core/common/atomic_file.h"
#include "core/common/error.h"
#include "core/common/progress.h"
#include "core/formats/labels_folder.h"
#include "core/formats/occupancy_io.h"
#include "core/metrics/lidar_consistency.h"
#include "core/ontology/ontology.h"
#include "core/pipeline/generate.h"
#include "core/rellis/sequence.h"
#include "core/rellis/sequence_writer.h"
#include "tests/support/test_support.h"

using namespace wildocc;
namespace fs = std::filesystem;

namespace {
// 6 × 4 × 2 m ahead of the sensor, 0.2 m voxels; the default sensor_to_ego
// (ego (x, y, z) is os1 (−x, −y, z)).
GridSpec wall_grid() { return GridSpec::from_range({0, -2, -1, 6, 2, 1}, 0.2); }

// Returns on the plane ego x = 4.1 over |y| ≤ 1.5, |z| ≤ 0.8, 1 cm apart: 301 × 161.
std::vector<LidarPoint> wall_records() {
  std::vector<LidarPoint> records;
  for (int a = 0; a <= 300; ++a)
    for (int b = 0; b <= 160; ++b)
      records.push_back({-4.1f, static_cast<float>(1.5 - 0.01 * a), static_cast<float>(-0.8 + 0.01 * b), 0.01f});
  return records;
}

void mark_block(OccupancyGrid& grid, const GridSpec& g, int i0, int i1, int j0, int j1, int k0, int k1, uint8_t label) {
  for (int i = i0; i <= i1; ++i)
    for (int j = j0; j <= j1; ++j)
      for (int k = k0; k <= k1; ++k) grid.labels()[g.linear_index(i, j, k)] = label;
}
}  // namespace

class TestLidarConsistency : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;
  SilentProgress quiet_;
  fs::path path(const std::string& name) { return fs::path(tmp_.path().toStdString()) / name; }
  const Ontology& ontology() { return Ontology::default_ontology(); }

  fs::path write_folder(const std::string& name, const OccupancyGrid& grid, const GridSpec& g) {
    const fs::path dir = path(name);
    fs::create_directories(dir);
    record_labels_folder(dir, OccupancyFormat::WildOcc, g);
    write_occupancy(dir / "000000.npy", grid, OccupancyFormat::WildOcc, g, ontology());
    return dir;
  }

 private slots:
  // The wall's own voxels: every return recalled, nothing in seen free space
  // (score 1). A block floating before the wall, where every ray passed and
  // no return lies, is 8 violating voxels; one behind the wall, which no ray
  // reached, is none. Labels one voxel off still recall (a face neighbour),
  // two voxels off do not; an empty folder recalls nothing (score 0).
  void a_floating_block_violates_free_space_and_a_hidden_one_does_not() {
    const fs::path root = path("wall");
    SequenceWriter writer(root);
    const std::vector<LidarPoint> records = wall_records();
    writer.write_scan(0, records, std::vector<uint16_t>(records.size(), 3));  // grass
    writer.write_poses({Eigen::Isometry3d::Identity()});
    const Sequence seq = Sequence::open(root);
    const GridSpec g = wall_grid();
    const uint8_t grass = ontology().to_occupancy(3);
    OccupancyGrid wall(g.dims);
    size_t wall_voxels = 0;
    for (const LidarPoint& r : records)
      if (const auto v = g.voxel_of(g.sensor_to_ego * Eigen::Vector3d(r.x, r.y, r.z))) {
        uint8_t& l = wall.labels()[g.linear_index((*v)[0], (*v)[1], (*v)[2])];
        wall_voxels += l == kEmpty;
        l = grass;
      }
    // i = 20; y from −1.5 to 1.5: j 2-17; z from −0.8 to 0.8: k 1-9, the rim
    // rows (on voxel faces, rounded to float) on either side: k 0-9.
    QVERIFY2(wall_voxels >= 16 * 9 && wall_voxels <= 16 * 10, qPrintable(QString::number(wall_voxels)));
    OccupancyGrid floating = wall;
    mark_block(floating, g, 10, 11, 9, 10, 4, 5, grass);  // 2 m ahead, on the axis of the rays
    mark_block(floating, g, 25, 26, 9, 10, 4, 5, grass);  // 1 m behind the wall
    OccupancyGrid one_off(g.dims), two_off(g.dims);
    for (size_t v = 0; v < wall.size(); ++v)
      if (wall.labels()[v] != kEmpty) {
        const auto [i, j, k] = g.unravel(v);
        one_off.labels()[g.linear_index(i + 1, j, k)] = grass;
        two_off.labels()[g.linear_index(i + 2, j, k)] = grass;
      }
    const auto score = [&](const std::string& name, const OccupancyGrid& grid) {
      return evaluate_lidar_consistency(seq, write_folder(name, grid, g), {}, quiet_);
    };
    const LidarConsistency exact = score("exact", wall), with_blocks = score("floating", floating),
                           shifted = score("one-off", one_off), far = score("two-off", two_off),
                           empty = score("empty", OccupancyGrid(g.dims));
    QCOMPARE(exact.rays, records.size());
    QCOMPARE(exact.all.returns, double(records.size()));
    QCOMPARE(exact.all.recall(), 1.0);
    QCOMPARE(exact.all.free_violation(), 0.0);
    QCOMPARE(exact.score(), 1.0);
    QCOMPARE(with_blocks.all.recall(), 1.0);
    QCOMPARE(with_blocks.all.violating, 8.0);
    QCOMPARE(with_blocks.all.occupied, double(wall_voxels + 16));
    QCOMPARE(with_blocks.per_class.at(grass).violating, 8.0);
    QVERIFY(with_blocks.score() < exact.score());
    QCOMPARE(shifted.all.recall(), 1.0);
    QCOMPARE(far.all.recall(), 0.0);
    QCOMPARE(far.all.free_violation(), 0.0);  // behind the wall: nobody saw it free
    QCOMPARE(empty.all.recall(), 0.0);
    QCOMPARE(empty.score(), 0.0);
    // The score, the sweep rendered through the grid: every ray meets the
    // wall within 1 m of its return; the rays through the floating block
    // meet it 2 m early; in the empty grid every ray misses.
    QCOMPARE(exact.all.rendered, double(records.size()));
    QCOMPARE(exact.all.early + exact.all.missed, 0.0);
    QVERIFY(with_blocks.all.early > 100 && with_blocks.all.missed == 0);
    QCOMPARE(empty.all.missed, empty.all.rendered);
    // The class at the voxel met: the wall labelled tree agrees in depth, not in class.
    OccupancyGrid tree_wall = wall;
    for (uint8_t& l : tree_wall.labels())
      if (l != kEmpty) l = ontology().find_occupancy("tree")->id;
    const LidarConsistency relabelled = score("tree-wall", tree_wall);
    QCOMPARE(exact.all.class_agreement(), 1.0);
    QCOMPARE(relabelled.all.depth_agreement(), 1.0);
    QCOMPARE(relabelled.all.class_agreement(), 0.0);
    qInfo("exact %.4f, floating blocks %.4f (violation %.4f), two voxels off %.4f, empty %.4f", exact.score(),
          with_blocks.score(), with_blocks.all.free_violation(), far.score(), empty.score());
    // The CLI: the table, and the JSON the issue names.
    const fs::path json = path("lidar.json");
    const auto run = test::run_cli({"eval", "--lidar", QString::fromStdString(root.string()), "--pred",
                                    QString::fromStdString(path("floating").string()), "--json",
                                    QString::fromStdString(json.string()), "-q"});
    QVERIFY2(run.code == 0, qPrintable(run.output));
    QVERIFY2(run.output.contains("free-space violation"), qPrintable(run.output));
    const nlohmann::json j = nlohmann::json::parse(read_file(json)).at("lidar");
    QCOMPARE(j.at("score").get<double>(), with_blocks.score());
    QCOMPARE(j.at("recall").get<double>(), 1.0);
    QCOMPARE(j.at("free_violation").get<double>(), with_blocks.all.free_violation());
    QCOMPARE(j.at("rays").get<size_t>(), records.size());
    QVERIFY(j.at("per_class").contains("grass"));
    // Bad input: a clear error, no JSON.
    const auto bad = test::run_cli({"eval", "--lidar", QString::fromStdString(root.string()), "--pred",
                                    QString::fromStdString(path("nowhere").string())});
    QVERIFY(bad.code != 0 && bad.output.contains("nowhere"));
  }

  // --hold-out-every 5 keeps the window's scans 4 and 9 out of the
  // aggregation (their grids still written, another config hash), and
  // --held-out scores against those scans' rays only; a folder generated
  // without held-out scans is refused.
  void held_out_scans_stay_out_of_the_aggregation_and_score_the_labels() {
    const fs::path seq_root = test::synthesize_plot(path("world"), 10);
    const Sequence seq = Sequence::open(seq_root);
    GtConfig c = GtConfig::paper_depths();
    c.depth_ground = c.depth_non_ground = c.depth_single = 6;
    c.masks = false;
    GtConfig held = c;
    held.hold_out_every = 5;
    QVERIFY(held.hash(ontology()) != c.hash(ontology()));
    const GenerateReport all = generate_ground_truth(seq, path("all"), c, quiet_);
    const GenerateReport kept = generate_ground_truth(seq, path("held"), held, quiet_);
    QCOMPARE(kept.scans_written, size_t(10));
    size_t held_out_points = 0;
    for (size_t i : {4, 9}) held_out_points += seq.load_scan(i).points.size();
    QCOMPARE(kept.windows.at(0).raw_points, all.windows.at(0).raw_points - held_out_points);
    QVERIFY(kept.windows.at(0).points < all.windows.at(0).points);
    LidarConsistencyOptions options;
    options.held_out = true;
    const LidarConsistency score = evaluate_lidar_consistency(seq, path("held"), options, quiet_);
    QCOMPARE(score.hold_out_every, size_t(5));
    QCOMPARE(score.scans, size_t(10));
    const LidarConsistency every = evaluate_lidar_consistency(seq, path("held"), {}, quiet_);
    QVERIFY(score.rays > 0 && score.rays < every.rays / 4);
    qInfo("held out: score %.4f (recall %.4f, violation %.4f), all scans' returns: %.4f", score.score(), score.all.recall(),
          score.all.free_violation(), every.score());
    QVERIFY(score.all.recall() > 0.9);
    QVERIFY_EXCEPTION_THROWN(evaluate_lidar_consistency(seq, path("all"), options, quiet_), DataError);
  }
};

QTEST_GUILESS_MAIN(TestLidarConsistency)
#include "test_lidar_consistency.moc"
