#pragma once
// OFFOcc's losses (SPEC §6): cross-entropy + Lovász-softmax on the voxels,
// KL depth loss against a Gaussian around the LiDAR depth, and the masked
// cosine distillation from the LiDAR teacher's volume. LibTorch only.
#include <torch/torch.h>

namespace wildocc {

inline constexpr int64_t kIgnoreLabel = 255;

// logits [B, K, X, Y, Z], labels [B, X, Y, Z] int64 (255 ignored).
torch::Tensor lovasz_softmax(const torch::Tensor& logits, const torch::Tensor& labels);
// The depth loss's target: per known depth (metres, [N]) a Gaussian over the
// D bins, σ one bin, normalised: [N, D].
torch::Tensor depth_bin_target(const torch::Tensor& depth, int64_t bins, double depth_min, double depth_step);
// depth_logits [B, D, H, W]; target [B, H, W] metres, 0 where unknown.
torch::Tensor depth_kl_loss(const torch::Tensor& depth_logits, const torch::Tensor& target, double depth_min,
                            double depth_step);
// 1 − cos(student, teacher) averaged over `mask` voxels ([B, X', Y', Z'] bool).
torch::Tensor distillation_loss(const torch::Tensor& student, const torch::Tensor& teacher, const torch::Tensor& mask);
// The occupied voxels (not empty, not ignore) of labels, pooled to the feature volume.
torch::Tensor occupied_mask(const torch::Tensor& labels, int stride);

}  // namespace wildocc
