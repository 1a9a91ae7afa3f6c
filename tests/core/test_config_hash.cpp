// The config hash that scans and manifests record (issue 34, fault 7): the
// same value on every machine and standard library, and the ontology and the
// pipeline's version in it (issue 35), so a rerun or resume with another
// --ontology or another version never keeps the first run's scans as done.
#include <QtTest/QtTest>

#include "core/common/error.h"
#include "core/common/fnv1a.h"
#include "core/common/progress.h"
#include "core/formats/occupancy_io.h"
#include "core/ontology/ontology.h"
#include "core/pipeline/generate.h"
#include "core/pipeline/generate_manifest.h"
#include "core/pipeline/gt_config.h"
#include "core/rellis/layout.h"
#include "core/rellis/sequence.h"
#include "tests/support/test_support.h"

using namespace wildocc;
namespace fs = std::filesystem;

namespace {
// Two raw classes and three occupancy classes: a fixed input for the pinned hash.
constexpr const char* kTinyOntology = R"(name: tiny
raw_classes:
  - {id: 0, name: void,  color: [0, 0, 0],     occupancy: ignore}
  - {id: 3, name: grass, color: [0, 102, 0],   occupancy: grass}
occupancy_classes:
  - {id: 0,   name: empty,  color: [255, 255, 255]}
  - {id: 1,   name: grass,  color: [0, 102, 0], evaluated: true}
  - {id: 255, name: ignore, color: [0, 0, 0]}
)";

std::string default_ontology_text() { return test::read_bytes(WILDOCC_RESOURCE_DIR "/ontology/rellis3d.yaml"); }

// The shipped ontology with one line replaced.
Ontology edited_ontology(const std::string& line, const std::string& replacement) {
  std::string text = default_ontology_text();
  const size_t at = text.find(line);
  if (at == std::string::npos) throw Error("the ontology has no line '" + line + "'");
  return Ontology::parse(text.replace(at, line.size(), replacement), "edited.yaml");
}

constexpr const char* kBushLine = "{id: 19, name: bush,     color: [255, 153, 204], occupancy: bush}";

size_t voxels_of_class(const fs::path& file, uint8_t cls, const GridSpec& grid) {
  const OccupancyGrid g = read_occupancy(file, OccupancyFormat::WildOcc, grid, Ontology::default_ontology());
  return static_cast<size_t>(std::count(g.labels().begin(), g.labels().end(), cls));
}
}  // namespace

class TestConfigHash : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;
  SilentProgress quiet_;
  fs::path seq_;
  fs::path path(const std::string& name) { return fs::path(tmp_.path().toStdString()) / name; }
  // What is written matters here, not how good it is.
  GtConfig cheap_config() {
    GtConfig c = GtConfig::paper_depths();
    c.depth_ground = 6;
    c.depth_non_ground = 6;
    return c;
  }

 private slots:
  void initTestCase() { seq_ = test::synthesize_plot(path("world"), 6); }

  // The project's FNV-1a, pinned. Its offset basis is 1469598103934665603,
  // not the published 14695981039346656037 (a digit short, fnv1a.h): every
  // stored digest depends on it, so it stays; it is the same everywhere.
  void fnv1a_gives_fixed_values() {
    QCOMPARE(fnv1a("", 0), 0x14650fb0739d0383ull);
    QCOMPARE(fnv1a("a", 1), 0x44bd8ad473cd9906ull);
    QCOMPARE(fnv1a("foobar", 6), 0x88fad7c0a8ff07f2ull);
    QCOMPARE(fnv1a("bar", 3, fnv1a("foo", 3)), fnv1a("foobar", 6));  // chained: one digest of both
  }

  // std::hash<std::string> was used before: another standard library, another value.
  void the_config_hash_is_a_fixed_fnv1a_value_for_a_fixed_input() {
    const Ontology tiny = Ontology::parse(kTinyOntology, "tiny.yaml");
    QCOMPARE(ontology_digest_text(tiny),
             std::string("raw 0 void -> 255\nraw 3 grass -> 1\noccupancy 0 empty\noccupancy 1 grass evaluated\n"
                         "occupancy 255 ignore\n"));
    const GtConfig paper = GtConfig::paper_depths();
    const std::string json = paper.to_json(), classes = ontology_digest_text(tiny), tool = "wildocc generate 0.1.0";
    char expected[17];
    std::snprintf(expected, sizeof expected, "%016llx",
                  static_cast<unsigned long long>(
                      fnv1a(tool.data(), tool.size(), fnv1a(classes.data(), classes.size(), fnv1a(json.data(), json.size())))));
    QCOMPARE(paper.hash(tiny, "0.1.0"), std::string(expected));
    // Computed apart from this code (Python, over the same bytes): 988 bytes of JSON, classes and
    // version. Before the version was in the hash (issue 35), the 881 bytes without it gave
    // 40d77c782674034b; before unlabelled_points (default drop, in the JSON) 903 bytes gave
    // 382fc51eef0556de; before the masks (issue 36, on by default, in the JSON) 934 bytes gave
    // 0c87f7d78d5f173b, which the same config without masks still gives; with mask_lidar alone,
    // before mask_camera, 969 bytes gave f075c07e71e13789.
    QCOMPARE(QString::fromStdString(paper.hash(tiny, "0.1.0")), QString("d4d57547e54be3fd"));
    QCOMPARE(QString::fromStdString(paper.hash(tiny, "0.2.0")), QString("de3d8047ead60060"));
    GtConfig without_masks = paper;
    without_masks.masks = false;
    QCOMPARE(QString::fromStdString(without_masks.hash(tiny, "0.1.0")), QString("0c87f7d78d5f173b"));
  }

  // Another version of the pipeline may write other grids from the same
  // config: its scans must not pass for this version's finished work (issue 35).
  void the_pipeline_version_is_in_the_hash() {
    const Ontology& shipped = Ontology::default_ontology();
    const GtConfig c;
    QCOMPARE(c.hash(shipped), c.hash(shipped, kGenerateVersion));
    QVERIFY(c.hash(shipped, "0.1.0") != c.hash(shipped, "0.1.1"));
    QVERIFY(c.hash(shipped, kGenerateVersion) != c.hash(shipped, std::string(kGenerateVersion) + "-next"));
    QVERIFY(GtConfig::paper_depths().hash(shipped, "0.1.0") != c.hash(shipped, "0.1.0"));  // the config still counts
  }

  void the_ontology_is_in_the_hash_and_its_colours_are_not() {
    const Ontology& shipped = Ontology::default_ontology();
    const GtConfig c;
    QCOMPARE(c.hash(Ontology::parse(default_ontology_text(), "copy.yaml")), c.hash(shipped));
    const Ontology bush_is_other = edited_ontology(kBushLine, "{id: 19, name: bush, color: [255, 153, 204], occupancy: other}");
    QVERIFY(c.hash(bush_is_other) != c.hash(shipped));
    const Ontology bush_moves = edited_ontology(kBushLine, "{id: 19, name: bush, color: [255, 153, 204], occupancy: bush, dynamic: true}");
    QVERIFY(c.hash(bush_moves) != c.hash(shipped));
    const Ontology bush_is_blue = edited_ontology(kBushLine, "{id: 19, name: bush, color: [0, 0, 255], occupancy: bush}");
    QCOMPARE(c.hash(bush_is_blue), c.hash(shipped));  // a colour changes no grid
  }

  // Run with the shipped ontology, then with one where bush is "other": the
  // second used to skip every scan as done and keep the first's bush voxels.
  void a_rerun_with_another_ontology_rewrites_or_refuses() {
    const GtConfig c = cheap_config();
    const fs::path out = path("two-ontologies");
    const Sequence shipped = Sequence::open(seq_);
    QCOMPARE(generate_ground_truth(shipped, out, c, quiet_).scans_written, size_t(6));
    size_t bush = 0;
    for (uint32_t frame = 0; frame < 6; ++frame) bush += voxels_of_class(out / (layout::frame_name(frame) + ".npy"), 3, c.grid);
    QVERIFY2(bush > 0, "the plot has bushes");
    const Ontology other = edited_ontology(kBushLine, "{id: 19, name: bush, color: [255, 153, 204], occupancy: other}");
    const Sequence with_other = Sequence::open(seq_, other);
    const std::string before = test::read_bytes(out / "000002.npy");
    WILDOCC_EXPECT_DATA_ERROR(generate_ground_truth(with_other, out, c, quiet_, std::nullopt, std::nullopt, OnConfigChange::Refuse),
                              "6 scans were generated with another config");
    QCOMPARE(test::read_bytes(out / "000002.npy"), before);
    const GenerateReport again = generate_ground_truth(with_other, out, c, quiet_);
    QCOMPARE(again.scans_written, size_t(6));
    QCOMPARE(again.scans_rewritten_other_config, size_t(6));
    for (uint32_t frame = 0; frame < 6; ++frame)
      QCOMPARE(voxels_of_class(out / (layout::frame_name(frame) + ".npy"), 3, c.grid), size_t(0));
    QCOMPARE(generate_ground_truth(with_other, out, c, quiet_).scans_written, size_t(0));  // now done
  }
};

QTEST_GUILESS_MAIN(TestConfigHash)
#include "test_config_hash.moc"
