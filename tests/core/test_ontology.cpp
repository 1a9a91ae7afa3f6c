// The ontology is data (resources/ontology/rellis3d.yaml), validated on load.
#include <QtTest/QtTest>

#include "core/ontology/ontology.h"
#include "tests/support/test_support.h"

using namespace wildocc;

namespace {
const char* kValid = R"(name: tiny
raw_classes:
  - {id: 0, name: void, color: [0, 0, 0], occupancy: ignore}
  - {id: 3, name: grass, color: [0, 102, 0], occupancy: grass}
occupancy_classes:
  - {id: 0, name: empty, color: [255, 255, 255]}
  - {id: 1, name: grass, color: [0, 102, 0], evaluated: true}
  - {id: 255, name: ignore, color: [0, 0, 0]}
)";
std::string replace(std::string s, const std::string& from, const std::string& to) {
  s.replace(s.find(from), from.size(), to);
  return s;
}
}  // namespace

class TestOntology : public QObject {
  Q_OBJECT
 private slots:
  void default_ontology_maps_rellis_to_wildocc() {
    const Ontology& o = Ontology::default_ontology();
    QCOMPARE(o.raw_classes().size(), size_t(20));
    QCOMPARE(int(o.to_occupancy(3)), 1);    // grass
    QCOMPARE(int(o.to_occupancy(4)), 2);    // tree
    QCOMPARE(int(o.to_occupancy(19)), 3);   // bush
    QCOMPARE(int(o.to_occupancy(31)), 4);   // puddle
    QCOMPARE(int(o.to_occupancy(33)), 5);   // mud
    QCOMPARE(int(o.to_occupancy(27)), 6);   // barrier
    QCOMPARE(int(o.to_occupancy(34)), 7);   // rubble
    QCOMPARE(int(o.to_occupancy(1)), 8);    // dirt → other
    QCOMPARE(int(o.to_occupancy(0)), 255);  // void → ignore
    QCOMPARE(int(o.to_occupancy(99)), 255); // unknown → ignore
    QVERIFY(o.find_raw(17)->dynamic && o.find_raw(8)->dynamic && !o.find_raw(4)->dynamic);
    const auto evaluated = o.evaluated_ids();
    QCOMPARE(evaluated, (std::vector<uint8_t>{1, 2, 3, 4, 5, 6, 7}));
    QCOMPARE(o.find_raw(19)->color, (Rgb{255, 153, 204}));
  }

  void loads_the_resource_file_like_the_built_in_copy() {
    const Ontology o = Ontology::load(WILDOCC_RESOURCE_DIR "/ontology/rellis3d.yaml");
    QCOMPARE(o.raw_classes().size(), Ontology::default_ontology().raw_classes().size());
  }

  void parses_a_valid_file() {
    const Ontology o = Ontology::parse(kValid, "tiny.yaml");
    QCOMPARE(o.name(), std::string("tiny"));
    QCOMPARE(int(o.to_occupancy(3)), 1);
  }

  void rejects_invalid_files() {
    WILDOCC_EXPECT_DATA_ERROR(Ontology::parse(replace(kValid, "id: 3,", "id: 0,"), "a.yaml"), "a.yaml: raw class 0: duplicate id");
    WILDOCC_EXPECT_DATA_ERROR(Ontology::parse(replace(kValid, "[0, 102, 0], occ", "[0, 402, 0], occ"), "b.yaml"),
                              "color component 402 out of 0..255");
    WILDOCC_EXPECT_DATA_ERROR(Ontology::parse(replace(kValid, "occupancy: grass", "occupancy: lava"), "c.yaml"),
                              "occupancy 'lava' is not an occupancy class");
    WILDOCC_EXPECT_DATA_ERROR(Ontology::parse(replace(kValid, "  - {id: 255, name: ignore, color: [0, 0, 0]}\n", ""), "d.yaml"),
                              "class 255 (ignore) is required");
    WILDOCC_EXPECT_DATA_ERROR(Ontology::parse(replace(kValid, "occupancy: grass", "occupancy: empty"), "e.yaml"),
                              "cannot map to empty");
    WILDOCC_EXPECT_DATA_ERROR(Ontology::parse("name: [unclosed", "f.yaml"), "f.yaml: invalid YAML");
  }
};

QTEST_APPLESS_MAIN(TestOntology)
#include "test_ontology.moc"
