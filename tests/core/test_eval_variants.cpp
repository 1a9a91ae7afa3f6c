// `eval --mask all`, the voxels outside a mask, RayIoU and --per-scan
// (issue 37) on hand-built grids whose scores are known: every variant in
// one pass equals scoring each mask alone; a mask the truth lacks makes its
// variant absent, not all ones; RayIoU is 1 for the truth against itself and
// 0 for an empty prediction; a ground predicted one voxel thick upwards
// scores a higher mIoU than one with two voxels in three missing, and a lower
// RayIoU (grazing rays stop metres early on the extra layer).
#include <QtTest/QtTest>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/common/error.h"
#include "core/common/progress.h"
#include "core/formats/npy.h"
#include "core/formats/npz.h"
#include "core/formats/occupancy_io.h"
#include "core/metrics/evaluate.h"
#include "core/metrics/ray_iou.h"
#include "core/ontology/ontology.h"
#include "core/rellis/layout.h"
#include "tests/support/test_support.h"

using namespace wildocc;
namespace fs = std::filesystem;

namespace {
const GridSpec& grid() {
  static const GridSpec g = GridSpec::paper_default();
  return g;
}
uint8_t id(const char* name) { return Ontology::default_ontology().find_occupancy(std::string_view(name))->id; }

// A ground of grass one voxel thick at k = 5 (z from −1.0 to −0.8 m, the
// sensor at 0), a bush on it, a tree trunk.
OccupancyGrid scene() {
  OccupancyGrid g(grid().dims);
  for (int i = 0; i < g.dims()[0]; ++i)
    for (int j = 0; j < g.dims()[1]; ++j) g.set(i, j, 5, id("grass"));
  for (int i = 30; i < 34; ++i)
    for (int j = 40; j < 45; ++j)
      for (int k = 6; k < 9; ++k) g.set(i, j, k, id("bush"));
  for (int k = 6; k < 30; ++k) g.set(60, 60, k, id("tree"));
  return g;
}

// mask_lidar: the lower half of the grid (k < 20); mask_camera: x < 10 m (i < 50).
OccupancyGrid with_masks(OccupancyGrid g) {
  std::vector<uint8_t> lidar(g.size(), 0), camera(g.size(), 0);
  for (int i = 0; i < g.dims()[0]; ++i)
    for (int j = 0; j < g.dims()[1]; ++j)
      for (int k = 0; k < g.dims()[2]; ++k) {
        lidar[g.index(i, j, k)] = k < 20;
        camera[g.index(i, j, k)] = i < 50;
      }
  g.set_mask("mask_lidar", lidar);
  g.set_mask("mask_camera", camera);
  return g;
}

void write(const fs::path& dir, const std::string& stem, const OccupancyGrid& g, OccupancyFormat format) {
  fs::create_directories(dir);
  write_occupancy(dir / (stem + (format == OccupancyFormat::Occ3D ? ".npz" : ".npy")), g, format, grid(),
                  Ontology::default_ontology());
}
}  // namespace

class TestEvalVariants : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;
  SilentProgress quiet_;
  fs::path path(const std::string& name) { return fs::path(tmp_.path().toStdString()) / name; }
  EvalResult eval(const fs::path& truth, const fs::path& pred, const EvalOptions& o) {
    return evaluate_folders(truth, pred, o, Ontology::default_ontology(), quiet_);
  }

 private slots:
  void every_variant_in_one_pass_equals_each_mask_alone_and_says_what_lies_outside() {
    const OccupancyGrid truth = with_masks(scene());
    OccupancyGrid pred = scene();
    for (int j = 0; j < 100; ++j) pred.set(20, j, 5, kEmpty);  // a furrow missing (inside both masks)
    for (int k = 6; k < 30; ++k) pred.set(60, 60, k, kEmpty), pred.set(61, 60, k, id("tree"));  // the trunk one voxel off (outside the camera's)
    write(path("v/truth"), "000000", truth, OccupancyFormat::Occ3D);
    write(path("v/pred"), "000000", pred, OccupancyFormat::Occ3D);
    EvalOptions all;
    all.variants = parse_eval_variants("all");
    const EvalResult r = eval(path("v/truth"), path("v/pred"), all);
    QCOMPARE(r.variants.size(), size_t(4));
    for (const VariantResult& v : r.variants) {
      QVERIFY(!v.absent());
      EvalOptions one;
      if (v.variant.masks.size() == 1) one.mask = v.variant.masks.front();
      if (v.variant.masks.size() == 2) continue;  // no single mask is both
      const EvalResult alone = eval(path("v/truth"), path("v/pred"), one);
      QCOMPARE(v.inside.geometry_iou(), alone.matrix.geometry_iou());
      QCOMPARE(v.inside.miou(Ontology::default_ontology().evaluated_ids()), alone.matrix.miou(Ontology::default_ontology().evaluated_ids()));
      if (!one.mask.empty()) QCOMPARE(v.outside.total(), alone.outside.total());
    }
    // The camera's half holds the furrow, not the trunk: its tree IoU is
    // undefined inside and 0 outside; both masks score fewer voxels than either.
    const VariantResult& camera = r.variants[2];
    QVERIFY(std::isnan(camera.inside.class_iou(id("tree"))));
    QCOMPARE(camera.outside.class_iou(id("tree")), 0.0);
    QVERIFY(r.variants[3].inside.total() < std::min(r.variants[1].inside.total(), r.variants[2].inside.total()));
    QCOMPARE(r.variants[0].inside.total(), uint64_t(truth.size()));
    QCOMPARE(r.variants[1].inside.total() + r.variants[1].outside.total(), uint64_t(truth.size()));
    // The JSON names every variant and its outside.
    const std::string json = eval_json(r, Ontology::default_ontology());
    for (const char* key : {"\"none\"", "\"lidar\"", "\"camera\"", "\"lidar_and_camera\"", "\"outside\""})
      QVERIFY2(json.find(key) != std::string::npos, key);
  }

  // A truth without mask_camera: its variants are reported absent; scoring
  // that mask alone is refused, as before.
  void a_variant_whose_mask_is_missing_is_absent_not_all_ones() {
    OccupancyGrid truth = scene();
    truth.set_mask("mask_lidar", with_masks(scene()).masks().at("mask_lidar"));
    write(path("a/truth"), "000000", truth, OccupancyFormat::WildOcc);
    // The wildocc format keeps masks beside the labels: only mask_lidar there.
    std::map<std::string, NpyArray> arrays;
    arrays["mask_lidar"] = make_npy("|u1", {100, 100, 40}, truth.masks().at("mask_lidar"));
    write_npz(path("a/truth") / "000000_masks.npz", arrays);
    write(path("a/pred"), "000000", scene(), OccupancyFormat::WildOcc);
    EvalOptions all;
    all.variants = parse_eval_variants("all");
    const EvalResult r = eval(path("a/truth"), path("a/pred"), all);
    QVERIFY(!r.variants[0].absent());
    QVERIFY(!r.variants[1].absent());
    QVERIFY(r.variants[2].absent());
    QVERIFY(r.variants[3].absent());
    QCOMPARE(r.variants[2].missing_mask, std::string("mask_camera"));
    QCOMPARE(r.variants[2].inside.total(), uint64_t(0));
    QVERIFY(eval_json(r, Ontology::default_ontology()).find("\"absent\"") != std::string::npos);
    EvalOptions camera;
    camera.mask = "mask_camera";
    QVERIFY_EXCEPTION_THROWN(eval(path("a/truth"), path("a/pred"), camera), DataError);
    QVERIFY_EXCEPTION_THROWN(parse_eval_variants("none,none"), Error);
    QVERIFY_EXCEPTION_THROWN(parse_eval_variants("none,,camera"), Error);
  }

  void rayiou_is_one_for_the_truth_and_zero_for_nothing() {
    const OccupancyGrid truth = scene();
    const std::vector<Eigen::Vector3d> origins{own_sensor_origin(grid())};
    const auto directions = rayiou_directions();
    QCOMPARE(directions.size(), size_t(46 * 360));
    RayIouCounts same, none;
    same.add(truth, truth, grid(), origins, directions);
    none.add(truth, OccupancyGrid(grid().dims), grid(), origins, directions);
    const auto classes = Ontology::default_ontology().evaluated_ids();
    QVERIFY(same.rays() > 1000);
    QCOMPARE(same.rayiou(classes), 1.0);
    QCOMPARE(none.rayiou(classes), 0.0);
    QCOMPARE(none.rays(), same.rays());
  }

  // The thick-surface case: mIoU prefers the ground one voxel too thick,
  // RayIoU the one with holes.
  void a_ground_one_voxel_thick_wins_in_miou_and_loses_in_rayiou() {
    OccupancyGrid truth(grid().dims), thick(grid().dims), holes(grid().dims);
    for (int i = 0; i < 100; ++i)
      for (int j = 0; j < 100; ++j) {
        truth.set(i, j, 5, id("grass"));
        thick.set(i, j, 5, id("grass"));
        thick.set(i, j, 6, id("grass"));
        if ((i + j) % 3 == 0) holes.set(i, j, 5, id("grass"));
      }
    write(path("t/truth"), "000000", truth, OccupancyFormat::Occ3D);
    write(path("t/thick"), "000000", thick, OccupancyFormat::Occ3D);
    write(path("t/holes"), "000000", holes, OccupancyFormat::Occ3D);
    EvalOptions o;
    o.rayiou = true;
    const EvalResult a = eval(path("t/truth"), path("t/thick"), o), b = eval(path("t/truth"), path("t/holes"), o);
    const auto classes = Ontology::default_ontology().evaluated_ids();
    qInfo("thick: mIoU %.4f RayIoU %.4f (1 m %.4f); holes: mIoU %.4f RayIoU %.4f", a.matrix.miou(classes), a.rays.rayiou(classes),
          a.rays.rayiou(0, classes), b.matrix.miou(classes), b.rays.rayiou(classes));
    QVERIFY(a.matrix.miou(classes) > b.matrix.miou(classes));
    QVERIFY(a.rays.rayiou(classes) < b.rays.rayiou(classes));
    QVERIFY(a.rays.rayiou(classes) < 0.9);
    QCOMPARE(a.rays.rays(), b.rays.rays());
    QVERIFY(a.rayiou_origins.find("own") != std::string::npos);  // no sequence beside these folders
  }

  void per_scan_rows_name_every_scan_in_stem_order() {
    for (const char* stem : {"000002", "000000", "000001"}) {
      write(path("p/truth"), stem, with_masks(scene()), OccupancyFormat::Occ3D);
      OccupancyGrid pred = scene();
      if (std::string(stem) == "000001") pred = OccupancyGrid(grid().dims);
      write(path("p/pred"), stem, pred, OccupancyFormat::Occ3D);
    }
    EvalOptions o;
    o.variants = parse_eval_variants("none,camera");
    o.per_scan = true;
    const EvalResult r = eval(path("p/truth"), path("p/pred"), o);
    QCOMPARE(r.rows.size(), size_t(3));
    QCOMPARE(r.rows[1].stem, std::string("000001"));
    QCOMPARE(r.rows[1].variants[0].iou, 0.0);
    QCOMPARE(r.rows[0].variants[0].iou, 1.0);
    QCOMPARE(r.rows[1].predicted_occupied, uint64_t(0));
    std::istringstream csv(per_scan_csv(r));
    std::string header, line;
    std::getline(csv, header);
    QCOMPARE(header, std::string("sequence,stem,none_iou,none_miou,none_voxels,camera_iou,camera_miou,camera_voxels,rayiou,"
                                 "truth_occupied,predicted_occupied"));
    size_t lines = 0;
    while (std::getline(csv, line)) ++lines;
    QCOMPARE(lines, size_t(3));
  }
};

QTEST_GUILESS_MAIN(TestEvalVariants)
#include "test_eval_variants.moc"
