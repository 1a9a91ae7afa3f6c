#pragma once
// The trivial baselines OFFOcc must beat: every voxel empty, and per height
// layer the most frequent label of the training ground truth (empty included).
#include <filesystem>
#include <vector>

#include "core/grid/grid_spec.h"
#include "core/offocc/dataset.h"

namespace wildocc {

// The most frequent label of each z layer over the sources' labels.
std::vector<uint8_t> per_height_majority(const std::vector<DataSource>& train, const GridSpec& grid);
// Writes OUT/NNNNNN.npy for every scan of `source` (its split if given):
// `layers` empty → all empty, else voxel (i, j, k) takes layers[k].
size_t write_baseline(const DataSource& source, const std::vector<uint8_t>& layers, const GridSpec& grid,
                      const std::filesystem::path& out);

class Progress;

// The LiDAR copy, the strongest trivial baseline OFFOcc's LiDAR input allows:
// a voxel is occupied wherever any of the input's sweeps hit it, and empty
// elsewhere. Untrained, every hit voxel is grass; with a rule learned from
// training data, a hit voxel takes the most frequent label (empty included)
// of the training voxels hit at its height layer and intensity bin.
struct LidarCopyRule {
  std::vector<float> intensity_edges;  // ascending; bin b holds edges[b-1] <= i < edges[b]
  std::vector<uint8_t> labels;         // per (z layer, bin): labels[k * bins() + b]
  size_t bins() const { return intensity_edges.size() + 1; }
  size_t cell(int layer, float intensity) const;  // index into labels
  uint8_t label_of(int layer, float intensity) const { return labels[cell(layer, intensity)]; }
};

// Learns the rule from (at most `max_scans`, spread over) the sources' scans
// and labels, with `bins` intensity bins at the quantiles of hit voxels.
LidarCopyRule learn_lidar_copy_rule(const std::vector<DataSource>& train, const GridSpec& grid, size_t max_scans,
                                    int bins, Progress& progress);
// Writes OUT/NNNNNN.npy for every scan of `source`: the copy, all grass
// without a rule. Returns the scans written.
size_t write_lidar_copy(const DataSource& source, const LidarCopyRule* rule, const GridSpec& grid,
                        const std::filesystem::path& out, Progress& progress);

// The strongest trivial baseline without the LiDAR (what a camera-only model
// must beat): one fixed grid in the ego frame, learned from the training
// labels. Voxel v is occupied when the training scans have it occupied at
// least `threshold` of the time — the threshold of the best training IoU, of
// 1/64 … 63/64 — and takes the occupied label most frequent there.
struct EgoPrior {
  std::vector<uint8_t> labels;  // grid.voxel_count(), C order
  double threshold = 0, train_iou = 0;
  // Per voxel and class, the training scans that had it (class 0: empty or
  // ignored), voxel-major; the camera model starts from them.
  std::vector<uint32_t> class_counts;
  size_t classes = 0, scans = 0;
  size_t min_count = 0;  // the least count of occupied scans that the prior marks occupied (the threshold's)
};
EgoPrior learn_ego_prior(const std::vector<DataSource>& train, const GridSpec& grid, size_t max_scans, Progress& progress);
// The prior as logit offsets [classes][voxels] (class-major, the layout of a
// [1, K, X, Y, Z] tensor): smoothed log-frequencies, so their softmax is each
// voxel's class frequency. Classes past `classes` get the floor.
std::vector<float> ego_prior_logits(const EgoPrior& prior, int classes);
// The prior's threshold as a decision bias on "empty": the argmax of
// ego_prior_logits with it marks a voxel of one class occupied exactly where
// the prior does (voxels of several classes lean to empty).
double ego_prior_empty_bias(const EgoPrior& prior);
// Writes the prior as OUT/NNNNNN.npy for every scan of `source`.
size_t write_ego_prior(const DataSource& source, const EgoPrior& prior, const GridSpec& grid,
                       const std::filesystem::path& out);

}  // namespace wildocc
