#include "core/offocc/baselines.h"

#include <algorithm>
#include <array>
#include <map>

#include "core/common/atomic_file.h"
#include "core/common/error.h"
#include "core/formats/labels_folder.h"
#include "core/formats/occupancy_io.h"
#include "core/ontology/ontology.h"
#include "core/rellis/layout.h"
#include "core/rellis/sequence.h"

namespace wildocc {
namespace fs = std::filesystem;

std::vector<uint8_t> per_height_majority(const std::vector<DataSource>& train, const GridSpec& grid) {
  std::vector<std::array<uint64_t, 256>> counts(static_cast<size_t>(grid.dims[2]));
  for (auto& c : counts) c.fill(0);
  for (const auto& source : train) {
    if (!source.labels) throw Error(source.sequence.string() + ": the baseline needs a labels folder (SEQ:LABELS)");
    for (const auto& entry : fs::directory_iterator(*source.labels)) {
      const fs::path p = entry.path();
      const std::string stem = p.stem().string();
      if (p.extension() != ".npy" || stem.size() != 6 || !std::all_of(stem.begin(), stem.end(), ::isdigit)) continue;
      const OccupancyGrid g = read_occupancy(p, OccupancyFormat::WildOcc, grid, Ontology::default_ontology());
      for (size_t v = 0; v < g.size(); ++v) ++counts[static_cast<size_t>(grid.unravel(v)[2])][g.labels()[v]];
    }
  }
  std::vector<uint8_t> layers;
  for (const auto& c : counts) {
    auto best = std::max_element(c.begin(), c.end() - 1);  // never "ignore"
    layers.push_back(static_cast<uint8_t>(best - c.begin()));
  }
  return layers;
}

size_t write_baseline(const DataSource& source, const std::vector<uint8_t>& layers, const GridSpec& grid, const fs::path& out) {
  OffoccConfig config;
  config.temporal = false;
  DataSource unlabelled = source;
  unlabelled.labels.reset();
  const OffoccDataset data({unlabelled}, config, grid);
  OccupancyGrid g(grid.dims);
  if (!layers.empty())
    for (size_t v = 0; v < g.size(); ++v) g.labels()[v] = layers[static_cast<size_t>(grid.unravel(v)[2])];
  fs::create_directories(out);
  record_labels_folder(out, OccupancyFormat::WildOcc, grid);
  for (size_t i = 0; i < data.size(); ++i) {
    const Sequence& seq = data.sequence_of(i);
    write_occupancy(out / (layout::frame_name(seq.frame(data.scan_of(i))) + ".npy"), g, OccupancyFormat::WildOcc, grid, seq.ontology());
  }
  return data.size();
}

}  // namespace wildocc
