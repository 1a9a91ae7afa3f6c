// Every numeric key of a generate config walked through 0, a negative
// number, NaN and a huge number (issue 35, item 2): each is refused with a
// message naming the file, or it has the meaning the table below documents
// (resources/configs/generate.yaml says the same) — never a config that is
// accepted and then empties the output. A 0 for thin_* used to divide by zero
// and put the whole window's non-ground in one point: no tree, no bush, and a
// normal end.
#include <QtTest/QtTest>

#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <string>

#include "core/common/progress.h"
#include "core/formats/occupancy_io.h"
#include "core/ontology/ontology.h"
#include "core/pipeline/generate.h"
#include "core/pipeline/gt_config.h"
#include "core/rellis/sequence.h"
#include "tests/support/test_support.h"

using namespace wildocc;
namespace fs = std::filesystem;

namespace {
const char* const kValues[] = {"0", "-1", ".nan", "1e30"};

// What each key accepts of kValues, and what that means.
const std::map<std::string, std::set<std::string>>& accepted() {
  static const std::map<std::string, std::set<std::string>> table = {
      {"window", {}},
      {"thin_ground", {"0"}},              // no thinning: every ground point kept
      {"thin_non_ground", {"0"}},          // no thinning
      {"surface_thin_ground", {"0"}},      // Poisson gets the thinned cloud as it is
      {"surface_thin_non_ground", {"0"}},  // likewise
      {"crop_margin", {"0"}},              // points within the window's grids only
      {"normal_k", {}},
      {"depth_ground", {}},
      {"depth_non_ground", {}},
      {"depth_single", {}},
      {"cell_ground", {"0"}},  // the depth decides the cell
      {"cell_non_ground", {"0"}},
      {"cell_single", {"0"}},
      {"cell_own_mesh", {"0"}},
      {"tile", {"0"}},  // no tiles
      {"tile_non_ground", {"0"}},
      {"tile_margin", {"0"}},
      {"trim_distance_ground", {"0"}},  // no distance trim
      {"trim_distance_non_ground", {"0"}},
      {"trim_density_quantile", {"0"}},                    // no density trim
      {"trim_density_quantile_non_ground", {"0", "-1"}},  // -1: as trim_density_quantile
      {"min_piece_faces", {"0"}},                          // every piece kept
      {"k", {}},
      {"memory_cap_gb", {"0"}},  // 70 % of the memory available at start
  };
  return table;
}
}  // namespace

class TestConfigValues : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;
  fs::path dir() const { return fs::path(tmp_.path().toStdString()); }

  // Accepted, or refused as DataError naming the file; false for anything else (a crash is a crash).
  bool accepts(const std::string& yaml, std::string* why) {
    const fs::path file = dir() / "c.yaml";
    test::write_bytes(file, yaml);
    try {
      GtConfig::from_yaml_file(file);
      return true;
    } catch (const DataError& e) {
      *why = e.what();
      if (std::string(e.what()).find(file.string()) == std::string::npos) QTest::qFail("no file named", __FILE__, __LINE__);
      return false;
    }
  }

 private slots:
  // The table covers every numeric key of the shipped generate.yaml.
  void the_table_names_every_numeric_key_of_generate_yaml() {
    const std::string shipped = test::read_bytes(fs::path(WILDOCC_CONFIG_DIR) / "generate.yaml");
    std::istringstream lines(shipped);
    for (std::string line; std::getline(lines, line);) {
      const auto colon = line.find(':');
      if (line.empty() || line[0] == '#' || line[0] == ' ' || colon == std::string::npos) continue;
      const std::string key = line.substr(0, colon);
      std::istringstream value(line.substr(colon + 1, line.find('#') - colon - 1));
      double number = 0;
      std::string rest;
      const bool numeric = static_cast<bool>(value >> number) && !(value >> rest);  // the whole value is a number
      if (numeric) QVERIFY2(accepted().count(key), key.c_str());
    }
  }

  void every_key_takes_zero_negative_nan_and_huge_as_documented() {
    for (const auto& [key, ok] : accepted())
      for (const char* value : kValues) {
        std::string why;
        const bool took = accepts(key + ": " + value + "\n", &why);
        const std::string where = key + ": " + value + (took ? " accepted" : " refused (" + why + ")");
        QVERIFY2(took == ok.count(value) > 0, where.c_str());
      }
  }

  // The meaning of 0 run through the pipeline: no thinning keeps the trees
  // and bushes (they used to vanish), no distance trim keeps the mesh.
  void zeros_keep_the_scene_whole() {
    const fs::path seq = test::synthesize_plot(dir() / "world", 3);
    const Sequence sequence = Sequence::open(seq);
    const auto occupied_non_ground = [&](const GtConfig& c, const std::string& name) {
      SilentProgress quiet;
      const fs::path out = dir() / name;
      generate_ground_truth(sequence, out, c, quiet);
      const OccupancyGrid g = read_occupancy(out / "000001.npy", OccupancyFormat::WildOcc, c.grid, sequence.ontology());
      size_t trees_and_bushes = 0;
      for (uint8_t label : g.labels()) trees_and_bushes += label == 2 || label == 3;
      return trees_and_bushes;
    };
    GtConfig base = GtConfig::paper_depths();
    base.depth_ground = 7;
    base.depth_non_ground = 8;
    const size_t reference = occupied_non_ground(base, "reference");
    QVERIFY(reference > 100);
    GtConfig unthinned = base;
    unthinned.thin_ground = unthinned.thin_non_ground = 0;
    unthinned.check();
    QVERIFY2(occupied_non_ground(unthinned, "unthinned") > reference / 2, "trees and bushes kept without thinning");
    GtConfig untrimmed = base;
    untrimmed.trim_distance_ground = untrimmed.trim_distance_non_ground = 0;
    untrimmed.check();
    QVERIFY(occupied_non_ground(untrimmed, "untrimmed") >= reference);
  }
};

QTEST_GUILESS_MAIN(TestConfigValues)
#include "test_config_values.moc"
