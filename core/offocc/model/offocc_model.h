#pragma once
// The OFFOcc network (paper §IV) on LibTorch. Depends on LibTorch and the
// standard library only (and the plain OffoccConfig struct), so it also
// builds against the LibTorch inside a PyTorch install on a GPU machine.
// Heavy header: include it from few .cpp files only.
//
// Tensors (B = batch; volume V = X/s · Y/s · Z/s voxels, s = volume_stride):
//   lidar    [B, 4, X, Y, Z] float   per voxel: occupied, mean intensity, mean height in voxel, log(1+count)
//   image    [B, 3, H, W]    float   RGB, ImageNet-normalized
//   frustum  [B, D·Hf·Wf]    int64   the volume voxel each (depth bin, feature pixel) falls in, −1 outside
//   warp     [B, V]          int64   per current volume voxel, the previous frame's voxel holding it, −1 none
//   logits   [B, classes, X, Y, Z]    depth_logits [B, D, Hf, Wf]
#include <torch/torch.h>

#include <vector>

#include "core/offocc/offocc_config.h"

namespace wildocc {

enum class Modality { Lidar, Camera, Fusion };

struct FrameTensors {
  torch::Tensor lidar, image, frustum;
};

struct ModelInput {
  FrameTensors current;
  std::vector<FrameTensors> previous;  // k previous frames, nearest first
  std::vector<torch::Tensor> warp;     // one per previous frame
};

struct ModelOutput {
  torch::Tensor logits;
  torch::Tensor depth_logits;                 // camera branch only
  torch::Tensor lidar_volume, camera_volume;  // [B, C, X/s, Y/s, Z/s], the branches' aligned features
};

// ResNet-18/50/101 (basic or bottleneck blocks) returning strides 8, 16, 32.
class ResNetImpl : public torch::nn::Module {
 public:
  ResNetImpl(int depth, int width);
  std::vector<torch::Tensor> forward(torch::Tensor x);
  std::vector<int> out_channels;

 private:
  torch::nn::Sequential stem{nullptr}, layer1{nullptr}, layer2{nullptr}, layer3{nullptr}, layer4{nullptr};
};
TORCH_MODULE(ResNet);

// Conv + BatchNorm + ReLU, 2D and 3D (modules of their own: LibTorch's
// Sequential cannot hold a Sequential).
class ConvBnRelu2dImpl : public torch::nn::Module {
 public:
  ConvBnRelu2dImpl(int in, int out, int kernel, int stride);
  torch::Tensor forward(torch::Tensor x);

 private:
  torch::nn::Conv2d conv{nullptr};
  torch::nn::BatchNorm2d bn{nullptr};
};
TORCH_MODULE(ConvBnRelu2d);

class ConvBlock3dImpl : public torch::nn::Module {
 public:
  ConvBlock3dImpl(int in, int out, int stride = 1);
  torch::Tensor forward(torch::Tensor x);

 private:
  torch::nn::Conv3d conv{nullptr};
  torch::nn::BatchNorm3d bn{nullptr};
};
TORCH_MODULE(ConvBlock3d);
ConvBlock3d conv3d_block(int in, int out, int stride = 1);

class CameraBranchImpl : public torch::nn::Module {
 public:
  explicit CameraBranchImpl(const OffoccConfig& config);
  // The lifted volume [B, C, X/s, Y/s, Z/s] and the depth logits.
  std::pair<torch::Tensor, torch::Tensor> forward(const FrameTensors& frame);

 private:
  OffoccConfig config_;
  ResNet backbone{nullptr};
  torch::nn::ModuleList lateral{nullptr};
  torch::nn::Conv2d smooth{nullptr}, depth_net{nullptr};
  ConvBlock3d encoder{nullptr};
  torch::Tensor depth_prior;  // [1, D, Hf, Wf]: per-pixel depth-bin logit offsets (camera_depth_prior)
};
TORCH_MODULE(CameraBranch);

class LidarBranchImpl : public torch::nn::Module {
 public:
  explicit LidarBranchImpl(const OffoccConfig& config);
  // The stride-s feature volume [B, C, X/s, Y/s, Z/s]; `full_resolution`, when
  // given, receives the stem's features [B, C/2, X, Y, Z] for the head's skip.
  torch::Tensor forward(const FrameTensors& frame, torch::Tensor* full_resolution = nullptr);

 private:
  torch::nn::Sequential encoder{nullptr};
};
TORCH_MODULE(LidarBranch);

// k previous volumes moved into the current frame (nearest voxel) and
// concatenated with the current one, then a voxel encoder.
class TemporalAlignImpl : public torch::nn::Module {
 public:
  TemporalAlignImpl(int channels, int frames);
  torch::Tensor forward(torch::Tensor current, const std::vector<torch::Tensor>& previous,
                        const std::vector<torch::Tensor>& warp);

 private:
  ConvBlock3d encoder{nullptr};
};
TORCH_MODULE(TemporalAlign);

class OffoccModelImpl : public torch::nn::Module {
 public:
  OffoccModelImpl(const OffoccConfig& config, Modality modality);
  ModelOutput forward(const ModelInput& input);
  // Per-voxel labels [B, X, Y, Z] of forward's logits: their argmax after the
  // decision bias (the camera model's; none elsewhere).
  torch::Tensor labels(const torch::Tensor& logits) const;
  Modality modality() const { return modality_; }
  // The branch modules, for loading a teacher or a stage's weights.
  LidarBranch lidar_branch{nullptr};
  CameraBranch camera_branch{nullptr};
  TemporalAlign lidar_align{nullptr}, camera_align{nullptr};

 private:
  torch::Tensor lidar_volume(const ModelInput& input, torch::Tensor& full_resolution);
  torch::Tensor camera_volume(const ModelInput& input, torch::Tensor& depth_logits);
  OffoccConfig config_;
  Modality modality_;
  torch::nn::Conv3d gate{nullptr};  // the fusion's W
  torch::nn::Sequential head{nullptr};
  torch::nn::Conv3d lidar_skip{nullptr};  // full-resolution LiDAR features → logits (docs/offocc.md)
  torch::Tensor height_prior;             // [2, K, 1, 1, Z]: per-layer logit offsets, hit / not hit
  torch::Tensor ego_prior;                // [1, K, X, Y, Z]: the camera model's per-voxel logit offsets
  torch::Tensor decision_bias;            // [1, K, 1, 1, 1]: added to the logits before the argmax, not in the losses
};
TORCH_MODULE(OffoccModel);

}  // namespace wildocc
