// Per-class Poisson meshes and thinning of the ground-truth pipeline
// (own_mesh_classes, surface_thin_classes, trim_density_quantile_non_ground).
#include <QtTest/QtTest>
#include <set>

#include "core/common/progress.h"
#include "core/ontology/ontology.h"
#include "core/pipeline/aggregate.h"
#include "core/pipeline/generate.h"
#include "core/rellis/sequence.h"
#include "tests/support/test_support.h"

using namespace wildocc;
namespace fs = std::filesystem;

class TestMeshClasses : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;
  SilentProgress quiet_;
  fs::path seq_;
  fs::path path(const std::string& name) { return fs::path(tmp_.path().toStdString()) / name; }
  const Ontology& ontology() { return Ontology::default_ontology(); }
  GtConfig fast_config() {
    GtConfig c = GtConfig::paper_depths();
    c.depth_ground = 7;
    c.depth_non_ground = 8;
    c.depth_single = 8;
    return c;
  }

 private slots:
  void initTestCase() { seq_ = test::synthesize_plot(path("world"), 6); }

  // own_mesh_classes: the trees are a Poisson mesh of their own, with their
  // own surface thinning (surface_thin_classes); the rest of the non-ground
  // is trimmed by its own density quantile.
  void trees_get_a_mesh_of_their_own_with_their_own_thinning() {
    const Sequence seq = Sequence::open(seq_);
    GtConfig c = fast_config();
    c.min_piece_faces = 0;  // the small plot's pieces are small
    c.own_mesh_classes = {"tree"};
    c.surface_thin_classes = {{"tree", 0.16}};
    const uint16_t tree = ontology().find_raw("tree")->id;
    const AggregatedCloud cloud = aggregate_window(seq, 0, seq.size(), c, quiet_);
    const auto cells_of = [&](bool trees, double size) {
      std::set<uint64_t> cells;
      for (size_t i = 0; i < cloud.size(); ++i)
        if (!cloud.ground[i] && (cloud.labels[i] == tree) == trees) cells.insert(thinning_cell(cloud.points[i], size));
      return cells.size();
    };
    QVERIFY(cells_of(true, 0.16) >= 50 && cells_of(false, 0.12) >= 50);  // the plot has trees and other objects
    const GenerateReport own = generate_ground_truth(seq, path("own_tree"), c, quiet_);
    const WindowReport& w = own.windows.at(0);
    QCOMPARE(w.surface_points.at("non_ground_tree"), cells_of(true, 0.16));
    QCOMPARE(w.surface_points.at("non_ground"), cells_of(false, c.surface_thin_non_ground));
    QCOMPARE(w.depths.at("non_ground_tree").first, c.depth_non_ground);
    // cell_own_mesh: the trees' depth follows their extent and that cell, the rest keeps its depth.
    GtConfig own_cell = c;
    own_cell.cell_own_mesh = 0.5;
    const WindowReport cell = generate_ground_truth(seq, path("own_tree_cell"), own_cell, quiet_).windows.at(0);
    QVERIFY(cell.depths.at("non_ground_tree").second <= 0.5 && cell.depths.at("non_ground_tree").second > 0.25);
    QCOMPARE(cell.depths.at("non_ground").first, c.depth_non_ground);
    QVERIFY(own_cell.hash(ontology()) != c.hash(ontology()));
    // A harder trim of the rest drops faces of that mesh alone.
    GtConfig harder = c;
    harder.trim_density_quantile_non_ground = 0.5;
    const GenerateReport trimmed = generate_ground_truth(seq, path("own_tree_trimmed"), harder, quiet_);
    const WindowReport& h = trimmed.windows.at(0);
    QVERIFY2(h.faces < w.faces, (std::to_string(h.faces) + " vs " + std::to_string(w.faces)).c_str());
    QCOMPARE(h.surface_points, w.surface_points);
    // The settings are in the hash only when set, and checked.
    const std::string plain = GtConfig{}.hash(ontology());
    for (const GtConfig& changed : {c, harder}) QVERIFY(changed.hash(ontology()) != plain);
    GtConfig bad;
    bad.trim_density_quantile_non_ground = 1.5;
    QVERIFY_EXCEPTION_THROWN(bad.check(), Error);
    bad = GtConfig{};
    bad.surface_thin_classes = {{"tree", 0.001}};
    QVERIFY_EXCEPTION_THROWN(bad.check(), Error);
    bad = GtConfig{};
    bad.surface_thin_classes = {{"no_such_class", 0.2}};
    QVERIFY_EXCEPTION_THROWN(bad.surface_thin_by_raw_id(ontology()), Error);
    for (const char* refused : {"grass", "no_such_class"}) {
      bad = GtConfig{};
      bad.own_mesh_classes = {refused};
      QVERIFY_EXCEPTION_THROWN(bad.own_mesh_by_raw_id(ontology()), Error);
    }
  }
};

QTEST_GUILESS_MAIN(TestMeshClasses)
#include "test_mesh_classes.moc"
