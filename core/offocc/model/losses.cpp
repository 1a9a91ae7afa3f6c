#include "core/offocc/model/losses.h"

namespace wildocc {

torch::Tensor lovasz_softmax(const torch::Tensor& logits, const torch::Tensor& labels) {
  const int64_t classes = logits.size(1);
  const auto probs = logits.softmax(1).movedim(1, -1).reshape({-1, classes});
  const auto flat = labels.reshape({-1});
  const auto valid = flat != kIgnoreLabel;
  const auto p = probs.index({valid});
  const auto y = flat.index({valid});
  std::vector<torch::Tensor> per_class;
  for (int64_t c = 0; c < classes; ++c) {
    const auto fg = (y == c).to(p.dtype());
    if (fg.sum().item<double>() == 0) continue;  // classes present only, as Berman et al.
    const auto errors = (fg - p.select(1, c)).abs();
    const auto [sorted, order] = errors.sort(0, true);
    const auto fg_sorted = fg.index({order});
    // The Lovász extension's gradient of the Jaccard loss.
    const auto gts = fg_sorted.sum();
    const auto intersection = gts - fg_sorted.cumsum(0);
    const auto union_ = gts + (1 - fg_sorted).cumsum(0);
    auto jaccard = 1 - intersection / union_;
    if (jaccard.size(0) > 1) jaccard.slice(0, 1) = jaccard.slice(0, 1) - jaccard.slice(0, 0, -1).clone();
    per_class.push_back((sorted * jaccard).sum());
  }
  if (per_class.empty()) return logits.sum() * 0;
  return torch::stack(per_class).mean();
}

torch::Tensor depth_bin_target(const torch::Tensor& depth, int64_t bins, double depth_min, double depth_step) {
  const auto centres = depth_min + depth_step * (torch::arange(bins, depth.options()) + 0.5);
  auto q = (-0.5 * ((centres.unsqueeze(0) - depth.unsqueeze(1)) / depth_step).pow(2)).exp() + 1e-8;
  return q / q.sum(1, true);
}

torch::Tensor depth_kl_loss(const torch::Tensor& depth_logits, const torch::Tensor& target, double depth_min,
                            double depth_step) {
  const auto valid = target > 0;  // [B, H, W]
  if (valid.sum().item<int64_t>() == 0) return depth_logits.sum() * 0;
  const auto log_p = depth_logits.log_softmax(1).movedim(1, -1).index({valid});  // [N, D]
  const auto q = depth_bin_target(target.index({valid}), depth_logits.size(1), depth_min, depth_step);
  return (q * (q.log() - log_p)).sum(1).mean();
}

torch::Tensor distillation_loss(const torch::Tensor& student, const torch::Tensor& teacher, const torch::Tensor& mask) {
  if (mask.sum().item<int64_t>() == 0) return student.sum() * 0;
  const auto cosine = torch::nn::functional::cosine_similarity(
      student, teacher, torch::nn::functional::CosineSimilarityFuncOptions().dim(1));  // [B, X', Y', Z']
  return (1 - cosine.index({mask})).mean();
}

torch::Tensor occupied_mask(const torch::Tensor& labels, int stride) {
  const auto occupied = ((labels != 0) & (labels != kIgnoreLabel)).to(torch::kFloat).unsqueeze(1);
  return torch::max_pool3d(occupied, stride, stride).squeeze(1) > 0;
}

}  // namespace wildocc
