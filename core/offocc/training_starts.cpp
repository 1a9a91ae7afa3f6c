// How a trainer starts the network at the strongest trivial baseline its input
// allows (issue 13, docs/offocc.md): the LiDAR skip as the copy labelled by
// height, the camera model as the ego prior, its depth as the training depths.
#include "core/offocc/training_starts.h"

#include <algorithm>

#include "core/common/error.h"
#include "core/offocc/baselines.h"
#include "core/offocc/model/losses.h"
#include "core/ontology/ontology.h"

namespace wildocc {

// The LiDAR skip starts as the copy labelled by height (issue 13): the
// per-layer offsets become ln P(label | hit or not, z layer), counted over
// `scans` training scans spread evenly (add-one smoothed). With the skip's own
// "occupied where hit" start, the untrained network predicts the learned
// copy's labels rather than grass everywhere a sweep hit.
void start_as_the_learned_copy(OffoccModel& model, const OffoccDataset& train, const OffoccConfig& c, size_t scans) {
  const int64_t classes = c.num_classes, layers = c.grid[2];
  std::vector<double> counts(static_cast<size_t>(2 * classes * layers), 1.0);
  const size_t step = std::max<size_t>(1, train.size() / std::max<size_t>(1, scans));
  for (size_t i = 0; i < train.size(); i += step) {
    const std::vector<float> lidar = train.lidar_input(i);
    const std::vector<uint8_t> labels = train.labels_of(i);
    for (size_t v = 0; v < labels.size(); ++v) {
      if (labels[v] >= classes) continue;  // ignore
      const int64_t not_hit = lidar[v] > 0 ? 0 : 1, layer = static_cast<int64_t>(v) % layers;
      counts[static_cast<size_t>((not_hit * classes + labels[v]) * layers + layer)] += 1;
    }
  }
  auto prior = torch::tensor(std::vector<float>(counts.begin(), counts.end())).reshape({2, classes, 1, 1, layers});
  prior = (prior / prior.sum(1, true)).log();
  torch::NoGradGuard no_grad;
  // The dict must outlive the pointer find gives into it (a temporary's was
  // read after its end: ASan heap-use-after-free, test_cli's ablate run).
  auto parameters = model->named_parameters(false);
  torch::Tensor* offsets = parameters.find("height_prior");
  offsets->copy_(prior.to(offsets->device()));  // the caller checked it exists
}

// The camera branch's per-pixel depth offsets start as the log of the mean
// depth target over (at most `scans` of) the training scans: the depth
// distribution that minimises the depth term for a model blind to the image.
// A pixel never known gets uniform odds (a one-scan uniform pseudo-count).
void start_with_the_depth_prior(OffoccModel& model, const OffoccDataset& train, const OffoccConfig& c, size_t scans) {
  const int64_t bins = c.depth_bins(), pixels = static_cast<int64_t>(c.feature_height()) * c.feature_width();
  auto sum = torch::full({pixels, bins}, 1.0 / static_cast<double>(bins), torch::kDouble);
  auto count = torch::ones({pixels, 1}, torch::kDouble);
  const size_t step = std::max<size_t>(1, train.size() / std::max<size_t>(1, scans));
  for (size_t i = 0; i < train.size(); i += step) {
    const auto depth = torch::tensor(train.depth_target_of(i)).to(torch::kDouble);  // [pixels]
    const auto known = (depth > 0).nonzero().squeeze(1);
    sum.index_add_(0, known, depth_bin_target(depth.index({known}), bins, c.depth_min, c.depth_step));
    count.index_add_(0, known, torch::ones({known.size(0), 1}, torch::kDouble));
  }
  const auto prior = (sum / count).log().t().reshape({1, bins, c.feature_height(), c.feature_width()}).to(torch::kFloat);
  torch::NoGradGuard no_grad;
  auto parameters = model->named_parameters(true);  // outlives the pointer into it
  torch::Tensor* offsets = parameters.find("camera_branch.depth_prior");  // the caller checked it exists
  offsets->copy_(prior.to(offsets->device()));
}

// The camera model's per-voxel offsets start as the ego prior learned from
// (at most `scans` of) the training labels, and its decision bias as the
// prior's threshold: the untrained model predicts `wildocc baseline prior`'s grid.
void start_as_the_ego_prior(OffoccModel& model, const std::vector<DataSource>& train, const GridSpec& grid,
                            const OffoccConfig& c, size_t scans, Progress& progress) {
  const EgoPrior prior = learn_ego_prior(train, grid, scans, progress);
  const std::vector<float> logits = ego_prior_logits(prior, c.num_classes);
  torch::NoGradGuard no_grad;
  auto parameters = model->named_parameters(false);  // outlives the pointers into it
  auto buffers = model->named_buffers(false);
  torch::Tensor* offsets = parameters.find("ego_prior");  // the caller checked it exists
  if (offsets->numel() != static_cast<int64_t>(logits.size())) throw Error("the ego prior was learned on another grid than the model's");
  offsets->copy_(torch::tensor(logits).reshape(offsets->sizes()).to(offsets->device()));
  torch::Tensor* bias = buffers.find("decision_bias");
  if (!bias) throw Error("this camera model has no decision bias");
  bias->zero_();
  (*bias)[0][kEmpty].fill_(ego_prior_empty_bias(prior));
}


}  // namespace wildocc
