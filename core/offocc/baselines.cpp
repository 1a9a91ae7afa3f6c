#include "core/offocc/baselines.h"

#include <algorithm>
#include <cmath>
#include <array>
#include <map>

#include "core/common/atomic_file.h"
#include "core/common/error.h"
#include "core/common/folder_lock.h"
#include "core/common/progress.h"
#include "core/formats/labels_folder.h"
#include "core/formats/occupancy_io.h"
#include "core/ontology/ontology.h"
#include "core/rellis/layout.h"
#include "core/rellis/sequence.h"

namespace wildocc {
namespace fs = std::filesystem;

namespace {

OffoccDataset lidar_only_dataset(const std::vector<DataSource>& sources, const GridSpec& grid) {
  OffoccConfig config;  // the input every OFFOcc config sees: its sweeps, on the grid
  config.temporal = false;
  config.grid = grid.dims;
  return OffoccDataset(sources, config, grid);
}

// Evenly spread sample indices, at most `max` of them (0: all).
std::vector<size_t> spread(size_t total, size_t max) {
  const size_t n = max == 0 ? total : std::min(total, max);
  std::vector<size_t> picked;
  for (size_t s = 0; s < n; ++s) picked.push_back(s * total / n);
  return picked;
}

std::vector<float> quantile_edges(std::vector<float> values, int bins) {
  std::vector<float> edges;
  if (values.empty()) return edges;
  std::sort(values.begin(), values.end());
  for (int b = 1; b < bins; ++b) {
    const float edge = values[values.size() * static_cast<size_t>(b) / static_cast<size_t>(bins)];
    if (edges.empty() || edge > edges.back()) edges.push_back(edge);  // ties merge bins
  }
  return edges;
}

uint8_t grass_id() {
  const OccupancyClass* grass = Ontology::default_ontology().find_occupancy("grass");
  if (!grass) throw Error("the ontology has no 'grass' class for the LiDAR copy");
  return grass->id;
}

// The same grid for every scan of `source`.
size_t write_fixed_grid(const DataSource& source, const OccupancyGrid& g, const GridSpec& grid, const fs::path& out) {
  DataSource unlabelled = source;
  unlabelled.labels.reset();
  const OffoccDataset data = lidar_only_dataset({unlabelled}, grid);
  fs::create_directories(out);
  const FolderLock lock = FolderLock::acquire(out, "wildocc baseline");  // one writer per folder (output_folder.h)
  record_labels_folder(out, OccupancyFormat::WildOcc, grid);
  for (size_t i = 0; i < data.size(); ++i) {
    const Sequence& seq = data.sequence_of(i);
    write_occupancy(out / (layout::frame_name(seq.frame(data.scan_of(i))) + ".npy"), g, OccupancyFormat::WildOcc, grid, seq.ontology());
  }
  return data.size();
}

}  // namespace

std::vector<uint8_t> per_height_majority(const std::vector<DataSource>& train, const GridSpec& grid) {
  std::vector<std::array<uint64_t, 256>> counts(static_cast<size_t>(grid.dims[2]));
  for (auto& c : counts) c.fill(0);
  for (const auto& source : train) {
    if (!source.labels) throw Error(source.sequence.string() + ": the baseline needs a labels folder (SEQ:LABELS)");
    const FolderGridReader reader = folder_grid_reader(*source.labels, source.labels_format, grid, "the baseline's grid");
    for (const auto& entry : fs::directory_iterator(*source.labels)) {
      const fs::path p = entry.path();
      const std::string stem = p.stem().string();
      if (p.extension() != ".npy" || stem.size() != 6 || !std::all_of(stem.begin(), stem.end(), ::isdigit)) continue;
      const OccupancyGrid g = reader.read(p, source.labels_format, Ontology::default_ontology());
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
  OccupancyGrid g(grid.dims);
  if (!layers.empty())
    for (size_t v = 0; v < g.size(); ++v) g.labels()[v] = layers[static_cast<size_t>(grid.unravel(v)[2])];
  return write_fixed_grid(source, g, grid, out);
}

EgoPrior learn_ego_prior(const std::vector<DataSource>& train, const GridSpec& grid, size_t max_scans, Progress& progress) {
  for (const auto& source : train)
    if (!source.labels) throw Error(source.sequence.string() + ": the ego prior needs a labels folder (SEQ:LABELS)");
  const OffoccDataset data = lidar_only_dataset(train, grid);
  const std::vector<size_t> scans = spread(data.size(), max_scans);
  const size_t voxels = static_cast<size_t>(grid.voxel_count());
  size_t classes = 1;
  for (const auto& c : Ontology::default_ontology().occupancy_classes()) classes = std::max<size_t>(classes, c.id + 1u);
  std::vector<uint32_t> occupied(voxels, 0), per_class(voxels * classes, 0);
  size_t labelled_scans = 0;
  progress.begin("learning the ego-frame prior", scans.size());
  for (size_t n = 0; n < scans.size(); ++n) {
    progress.check_cancelled();
    const std::vector<uint8_t> labels = data.labels_of(scans[n]);
    for (size_t v = 0; v < voxels; ++v)
      if (labels[v] != kEmpty && labels[v] != kIgnore && labels[v] < classes) {
        ++occupied[v];
        ++per_class[v * classes + labels[v]];
      }
    ++labelled_scans;
    progress.advance(n + 1);
  }
  progress.end();
  if (labelled_scans == 0) throw Error("the ego prior found no labelled scan to learn from");
  // Training IoU of "occupied where the count reaches t": one histogram of the counts gives every t.
  std::vector<uint64_t> voxels_with(labelled_scans + 1, 0), hits_with(labelled_scans + 1, 0);
  uint64_t all_hits = 0;
  for (size_t v = 0; v < voxels; ++v) {
    ++voxels_with[occupied[v]];
    hits_with[occupied[v]] += occupied[v];
    all_hits += occupied[v];
  }
  EgoPrior prior;
  size_t best_count = labelled_scans + 1;
  for (int step = 1; step < 64; ++step) {
    const auto count = static_cast<size_t>(std::ceil(step / 64.0 * static_cast<double>(labelled_scans)));
    uint64_t tp = 0, predicted = 0;
    for (size_t c = std::max<size_t>(count, 1); c <= labelled_scans; ++c) {
      tp += hits_with[c];
      predicted += voxels_with[c];
    }
    const uint64_t fp = predicted * labelled_scans - tp, fn = all_hits - tp;
    const double iou = tp + fp + fn > 0 ? static_cast<double>(tp) / static_cast<double>(tp + fp + fn) : 0.0;
    if (iou > prior.train_iou) {
      prior.train_iou = iou;
      prior.threshold = step / 64.0;
      best_count = std::max<size_t>(count, 1);
    }
  }
  prior.labels.assign(voxels, kEmpty);
  for (size_t v = 0; v < voxels; ++v) {
    per_class[v * classes + kEmpty] = static_cast<uint32_t>(labelled_scans) - occupied[v];
    if (occupied[v] < best_count) continue;
    const uint32_t* c = &per_class[v * classes + 1];
    prior.labels[v] = static_cast<uint8_t>(std::max_element(c, c + classes - 1) - c + 1);
  }
  prior.class_counts = std::move(per_class);
  prior.classes = classes;
  prior.scans = labelled_scans;
  prior.min_count = best_count;
  return prior;
}

std::vector<float> ego_prior_logits(const EgoPrior& prior, int classes) {
  const size_t k = static_cast<size_t>(classes), voxels = prior.labels.size();
  // Half a scan of every class in every voxel, so no offset is -infinity.
  const double smoothing = 0.5, total = static_cast<double>(prior.scans) + smoothing * static_cast<double>(prior.classes);
  const float floor = static_cast<float>(std::log(smoothing / total));
  std::vector<float> logits(k * voxels, floor);
  for (size_t c = 0; c < std::min(k, prior.classes); ++c)
    for (size_t v = 0; v < voxels; ++v)
      logits[c * voxels + v] = static_cast<float>(std::log((prior.class_counts[v * prior.classes + c] + smoothing) / total));
  return logits;
}

double ego_prior_empty_bias(const EgoPrior& prior) {
  // With ½ scan of smoothing, a voxel seen n times as one class has the odds
  // (n + ½) / (S − n + ½) against empty: the bias is the odds at n = min_count − ½,
  // between the least count the prior marks occupied and the one below it.
  // (No voxel reached any count: min_count is S + 1, capped so the odds stay finite.)
  const double s = static_cast<double>(prior.scans), n = std::min(static_cast<double>(prior.min_count), s + 0.5);
  return std::log(n / (s - n + 1));
}

size_t write_ego_prior(const DataSource& source, const EgoPrior& prior, const GridSpec& grid, const fs::path& out) {
  if (prior.labels.size() != static_cast<size_t>(grid.voxel_count())) throw Error("the ego prior was learned on another grid");
  OccupancyGrid g(grid.dims);
  std::copy(prior.labels.begin(), prior.labels.end(), g.labels().begin());
  return write_fixed_grid(source, g, grid, out);
}


size_t LidarCopyRule::cell(int layer, float intensity) const {
  const auto bin = std::upper_bound(intensity_edges.begin(), intensity_edges.end(), intensity) - intensity_edges.begin();
  return static_cast<size_t>(layer) * bins() + static_cast<size_t>(bin);
}

LidarCopyRule learn_lidar_copy_rule(const std::vector<DataSource>& train, const GridSpec& grid, size_t max_scans, int bins,
                                    Progress& progress) {
  for (const auto& source : train)
    if (!source.labels) throw Error(source.sequence.string() + ": the LiDAR copy's rule needs a labels folder (SEQ:LABELS)");
  if (bins < 1) throw Error("the LiDAR copy needs at least one intensity bin");
  const OffoccDataset data = lidar_only_dataset(train, grid);
  const std::vector<size_t> scans = spread(data.size(), max_scans);
  const size_t voxels = static_cast<size_t>(grid.voxel_count());
  // One pass keeps each hit voxel's (layer, intensity, label); a second bins them.
  struct Hit {
    int layer;
    float intensity;
    uint8_t label;
  };
  std::vector<Hit> hits;
  progress.begin("learning the LiDAR copy's labels", scans.size());
  for (size_t n = 0; n < scans.size(); ++n) {
    progress.check_cancelled();
    const std::vector<float> lidar = data.lidar_input(scans[n]);
    const std::vector<uint8_t> labels = data.labels_of(scans[n]);
    for (size_t v = 0; v < voxels; ++v)
      if (lidar[v] > 0 && labels[v] != kIgnore) hits.push_back({grid.unravel(v)[2], lidar[voxels + v], labels[v]});
    progress.advance(n + 1);
  }
  progress.end();
  LidarCopyRule rule;
  std::vector<float> intensities;
  intensities.reserve(hits.size());
  for (const Hit& h : hits) intensities.push_back(h.intensity);
  rule.intensity_edges = quantile_edges(std::move(intensities), bins);
  std::vector<std::array<uint64_t, 256>> counts(static_cast<size_t>(grid.dims[2]) * rule.bins());
  for (auto& c : counts) c.fill(0);
  for (const Hit& h : hits) ++counts[rule.cell(h.layer, h.intensity)][h.label];
  const uint8_t fallback = grass_id();  // a (layer, bin) no training voxel fell in
  for (const auto& c : counts) {
    const auto best = std::max_element(c.begin(), c.end());
    rule.labels.push_back(*best == 0 ? fallback : static_cast<uint8_t>(best - c.begin()));
  }
  return rule;
}

size_t write_lidar_copy(const DataSource& source, const LidarCopyRule* rule, const GridSpec& grid, const fs::path& out,
                        Progress& progress) {
  DataSource unlabelled = source;
  unlabelled.labels.reset();
  const OffoccDataset data = lidar_only_dataset({unlabelled}, grid);
  if (rule && rule->labels.size() != static_cast<size_t>(grid.dims[2]) * rule->bins())
    throw Error("the LiDAR copy's rule was learned on another grid");
  const uint8_t grass = grass_id();
  const size_t voxels = static_cast<size_t>(grid.voxel_count());
  fs::create_directories(out);
  const FolderLock lock = FolderLock::acquire(out, "wildocc baseline");  // one writer per folder (output_folder.h)
  record_labels_folder(out, OccupancyFormat::WildOcc, grid);
  progress.begin("writing the LiDAR copy", data.size());
  for (size_t i = 0; i < data.size(); ++i) {
    progress.check_cancelled();
    const std::vector<float> lidar = data.lidar_input(i);
    OccupancyGrid g(grid.dims);
    for (size_t v = 0; v < voxels; ++v)
      if (lidar[v] > 0) g.labels()[v] = rule ? rule->label_of(grid.unravel(v)[2], lidar[voxels + v]) : grass;
    const Sequence& seq = data.sequence_of(i);
    write_occupancy(out / (layout::frame_name(seq.frame(data.scan_of(i))) + ".npy"), g, OccupancyFormat::WildOcc, grid, seq.ontology());
    progress.advance(i + 1);
  }
  progress.end();
  return data.size();
}

}  // namespace wildocc
