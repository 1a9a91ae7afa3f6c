#include "core/offocc/model/offocc_model.h"

#include <stdexcept>

namespace wildocc {
namespace nn = torch::nn;

namespace {
ConvBnRelu2d conv_bn_relu(int in, int out, int kernel, int stride) { return ConvBnRelu2d(in, out, kernel, stride); }

// ResNet's residual blocks: basic (two 3×3) or bottleneck (1×1, 3×3, 1×1 ×4).
class BlockImpl : public nn::Module {
 public:
  BlockImpl(int in, int planes, int stride, bool bottleneck) {
    const int out = bottleneck ? planes * 4 : planes;
    if (bottleneck) {
      body = nn::Sequential(conv_bn_relu(in, planes, 1, 1), conv_bn_relu(planes, planes, 3, stride),
                            nn::Conv2d(nn::Conv2dOptions(planes, out, 1).bias(false)), nn::BatchNorm2d(out));
    } else {
      body = nn::Sequential(conv_bn_relu(in, planes, 3, stride),
                            nn::Conv2d(nn::Conv2dOptions(planes, out, 3).padding(1).bias(false)), nn::BatchNorm2d(out));
    }
    register_module("body", body);
    if (stride != 1 || in != out) {
      shortcut = nn::Sequential(nn::Conv2d(nn::Conv2dOptions(in, out, 1).stride(stride).bias(false)), nn::BatchNorm2d(out));
      register_module("shortcut", shortcut);
    }
  }
  torch::Tensor forward(torch::Tensor x) {
    auto y = body->forward(x);
    return torch::relu(y + (shortcut.is_empty() ? x : shortcut->forward(x)));
  }

 private:
  nn::Sequential body{nullptr}, shortcut{nullptr};
};
TORCH_MODULE(Block);

// Scatter-adds [B, N, C] features into [B, C, V] by index (−1: dropped).
torch::Tensor splat(const torch::Tensor& features, const torch::Tensor& index, int64_t voxels) {
  const int64_t batch = features.size(0), channels = features.size(2);
  const auto offsets = torch::arange(batch, index.options()).unsqueeze(1) * voxels;
  const auto valid = index >= 0;
  const auto flat_index = (index + offsets).masked_select(valid);
  const auto flat_features = features.masked_select(valid.unsqueeze(2)).view({-1, channels});
  auto volume = torch::zeros({batch * voxels, channels}, features.options());
  volume.index_add_(0, flat_index, flat_features);
  return volume.view({batch, voxels, channels}).permute({0, 2, 1});
}
}  // namespace

ConvBnRelu2dImpl::ConvBnRelu2dImpl(int in, int out, int kernel, int stride) {
  conv = register_module("conv", nn::Conv2d(nn::Conv2dOptions(in, out, kernel).stride(stride).padding(kernel / 2).bias(false)));
  bn = register_module("bn", nn::BatchNorm2d(out));
}
torch::Tensor ConvBnRelu2dImpl::forward(torch::Tensor x) { return torch::relu(bn->forward(conv->forward(x))); }

ConvBlock3dImpl::ConvBlock3dImpl(int in, int out, int stride) {
  conv = register_module("conv", nn::Conv3d(nn::Conv3dOptions(in, out, 3).stride(stride).padding(1).bias(false)));
  bn = register_module("bn", nn::BatchNorm3d(out));
}
torch::Tensor ConvBlock3dImpl::forward(torch::Tensor x) { return torch::relu(bn->forward(conv->forward(x))); }

ConvBlock3d conv3d_block(int in, int out, int stride) {
  return ConvBlock3d(in, out, stride); }

ResNetImpl::ResNetImpl(int depth, int width) {
  std::vector<int> blocks;
  bool bottleneck = false;
  if (depth == 18) blocks = {2, 2, 2, 2};
  else if (depth == 50) blocks = {3, 4, 6, 3}, bottleneck = true;
  else if (depth == 101) blocks = {3, 4, 23, 3}, bottleneck = true;
  else throw std::invalid_argument("ResNet depth must be 18, 50 or 101");
  stem = nn::Sequential(ConvBnRelu2d(3, width, 7, 2), nn::MaxPool2d(nn::MaxPool2dOptions(3).stride(2).padding(1)));
  register_module("stem", stem);
  int in = width;
  nn::Sequential* layers[4] = {&layer1, &layer2, &layer3, &layer4};
  for (int l = 0; l < 4; ++l) {
    const int planes = width << l;
    nn::Sequential layer;
    for (int b = 0; b < blocks[static_cast<size_t>(l)]; ++b) {
      layer->push_back(Block(in, planes, b == 0 && l > 0 ? 2 : 1, bottleneck));
      in = bottleneck ? planes * 4 : planes;
    }
    *layers[l] = register_module("layer" + std::to_string(l + 1), layer);
    if (l >= 1) out_channels.push_back(in);
  }
}

std::vector<torch::Tensor> ResNetImpl::forward(torch::Tensor x) {
  x = layer1->forward(stem->forward(x));
  auto c3 = layer2->forward(x);
  auto c4 = layer3->forward(c3);
  auto c5 = layer4->forward(c4);
  return {c3, c4, c5};
}

CameraBranchImpl::CameraBranchImpl(const OffoccConfig& config) : config_(config) {
  backbone = register_module("backbone", ResNet(config.resnet_depth, config.resnet_width));
  lateral = register_module("lateral", nn::ModuleList());
  for (int c : backbone->out_channels) lateral->push_back(nn::Conv2d(nn::Conv2dOptions(c, config.fpn_channels, 1)));
  smooth = register_module("smooth", nn::Conv2d(nn::Conv2dOptions(config.fpn_channels, config.fpn_channels, 3).padding(1)));
  depth_net = register_module(
      "depth_net", nn::Conv2d(nn::Conv2dOptions(config.fpn_channels, config.depth_bins() + config.context_channels, 1)));
  encoder = register_module("encoder", conv3d_block(config.context_channels, config.voxel_channels));
  // An option, not the default: tiny's depth learned from 60 scans of one
  // world did not carry over to another (held-out depth term 2.00 → 1.67
  // while the training one fell 1.01 → 0.29). The camera is fixed on the
  // robot, so each pixel's depth has a distribution over the training scans;
  // its log is an offset the trainer starts from, and depth_net's depth rows
  // start at zero, so the untrained depth is that distribution (held-out
  // 1.62). Camera occupancy with it was no better over 3 seeds, learned or
  // kept fixed (docs/offocc.md).
  if (config.camera_depth_prior) {
    depth_prior = register_parameter("depth_prior", torch::zeros({1, config.depth_bins(), config.feature_height(), config.feature_width()}));
    torch::NoGradGuard no_grad;
    depth_net->weight.slice(0, 0, config.depth_bins()).zero_();
    depth_net->bias.slice(0, 0, config.depth_bins()).zero_();
  }
}

std::pair<torch::Tensor, torch::Tensor> CameraBranchImpl::forward(const FrameTensors& frame) {
  const auto levels = backbone->forward(frame.image);
  // FPN top-down to stride 8.
  torch::Tensor p = lateral[2]->as<nn::Conv2d>()->forward(levels[2]);
  for (int l = 1; l >= 0; --l) {
    const auto lat = lateral[static_cast<size_t>(l)]->as<nn::Conv2d>()->forward(levels[static_cast<size_t>(l)]);
    p = lat + torch::nn::functional::interpolate(
                  p, torch::nn::functional::InterpolateFuncOptions().size(std::vector<int64_t>{lat.size(2), lat.size(3)}).mode(torch::kNearest));
  }
  p = smooth->forward(torch::relu(p));
  // Lift: depth distribution × context, splatted into the voxel volume.
  const auto out = depth_net->forward(p);
  const int64_t bins = config_.depth_bins();
  auto depth_logits = out.slice(1, 0, bins);
  if (depth_prior.defined())
    depth_logits = config_.camera_learn_depth ? depth_logits + depth_prior : depth_prior.detach().expand_as(depth_logits);
  const auto context = out.slice(1, bins);
  const auto lifted = depth_logits.softmax(1).unsqueeze(1) * context.unsqueeze(2);  // [B, C, D, Hf, Wf]
  const int64_t b = lifted.size(0), c = lifted.size(1);
  const auto points = lifted.view({b, c, -1}).permute({0, 2, 1});                  // [B, D·Hf·Wf, C]
  const auto dims = config_.volume();
  const auto volume = splat(points, frame.frustum, config_.volume_voxels()).reshape({b, c, dims[0], dims[1], dims[2]});
  return {encoder->forward(volume), depth_logits};
}

LidarBranchImpl::LidarBranchImpl(const OffoccConfig& config) {
  // Dense 3D convs: the 100×100×40 grid is 400 k voxels, small enough that a
  // dense encoder beats the bookkeeping of sparse convs on a CPU (and Debian
  // has no sparse-conv library). Stride 2 to the feature volume.
  const int c = config.voxel_channels;
  encoder = register_module("encoder", nn::Sequential(conv3d_block(4, c / 2), conv3d_block(c / 2, c, config.volume_stride),
                                                      conv3d_block(c, c)));
}

torch::Tensor LidarBranchImpl::forward(const FrameTensors& frame, torch::Tensor* full_resolution) {
  auto x = encoder[0]->as<ConvBlock3d>()->forward(frame.lidar);
  if (full_resolution) *full_resolution = x;
  for (size_t l = 1; l < encoder->size(); ++l) x = encoder[l]->as<ConvBlock3d>()->forward(x);
  return x;
}

TemporalAlignImpl::TemporalAlignImpl(int channels, int frames) {
  encoder = register_module("encoder", conv3d_block(channels * (frames + 1), channels));
}

torch::Tensor TemporalAlignImpl::forward(torch::Tensor current, const std::vector<torch::Tensor>& previous,
                                         const std::vector<torch::Tensor>& warp) {
  std::vector<torch::Tensor> parts{current};
  const auto shape = current.sizes();
  for (size_t f = 0; f < previous.size(); ++f) {
    const auto flat = previous[f].flatten(2);                                   // [B, C, V]
    const auto index = warp[f].clamp_min(0).unsqueeze(1).expand({-1, flat.size(1), -1});
    const auto moved = flat.gather(2, index) * (warp[f] >= 0).unsqueeze(1).to(flat.dtype());
    parts.push_back(moved.view(shape));
  }
  return encoder->forward(torch::cat(parts, 1));
}

OffoccModelImpl::OffoccModelImpl(const OffoccConfig& config, Modality modality) : config_(config), modality_(modality) {
  const int c = config.voxel_channels, k = config.temporal ? config.temporal_frames : 0;
  if (modality != Modality::Camera) {
    lidar_branch = register_module("lidar_branch", LidarBranch(config));
    if (k > 0) lidar_align = register_module("lidar_align", TemporalAlign(c, k));
  }
  if (modality != Modality::Lidar) {
    camera_branch = register_module("camera_branch", CameraBranch(config));
    if (k > 0) camera_align = register_module("camera_align", TemporalAlign(c, k));
  }
  if (modality == Modality::Fusion) gate = register_module("gate", nn::Conv3d(nn::Conv3dOptions(2 * c, c, 3).padding(1)));
  // The head predicts each volume voxel's s³ sub-voxels at once (a 3D pixel
  // shuffle): a full-resolution 3×3×3 conv after upsampling cost 4× the rest
  // of the LiDAR model on a CPU.
  const int s = config.volume_stride;
  head = register_module("head", nn::Sequential(conv3d_block(c, c), nn::Conv3d(nn::Conv3dOptions(c, config.num_classes * s * s * s, 1))));
  // The stride-s volume blurs which voxel of each s³ block the sweeps hit, and
  // copying the hits alone beat the LiDAR model (issue 13: 56.0 against 13.5
  // geometry IoU; 58.5 against 17.0 with a skip from the stem's features
  // alone, docs/offocc.md). So a 1×1×1 conv from the full-resolution input and
  // stem features adds to the logits, and starts as the copy: "empty" loses
  // 3 where a sweep hit and leads by 1.5 where none did; the rest of the
  // network learns what to change.
  if (modality != Modality::Camera && config.lidar_skip) {
    lidar_skip = register_module("lidar_skip", nn::Conv3d(nn::Conv3dOptions(4 + c / 2, config.num_classes, 1)));
    torch::NoGradGuard no_grad;
    lidar_skip->weight.zero_();
    lidar_skip->bias.zero_();
    lidar_skip->weight[0][0].fill_(-3.0);  // class 0 (empty) ← input channel 0 (a sweep hit the voxel)
    lidar_skip->bias[0].fill_(1.5);
    // Convolutions do not see absolute height, which the per-height label of
    // hit voxels shows to matter (the learned LiDAR copy, docs/offocc.md): a
    // logit offset per class and z layer, one for hit voxels and one for the rest.
    height_prior = register_parameter("height_prior", torch::zeros({2, config.num_classes, 1, 1, config.grid[2]}));
  }
  // A camera sees no free space and no absolute position in the grid, and at
  // 60 training steps it learned to predict almost all empty (2.98 geometry
  // IoU against 26.29 for the fixed ego-frame prior, docs/offocc.md). So its
  // logits get a per-voxel offset that the trainer starts at the ego prior,
  // and the head's last layer starts at zero: the untrained camera model is
  // the prior, and what it learns from the image is a correction to it.
  if (modality == Modality::Camera && config.camera_ego_prior) {
    ego_prior = register_parameter("ego_prior", torch::zeros({1, config.num_classes, config.grid[0], config.grid[1], config.grid[2]}));
    // The losses train calibrated probabilities, and where the camera cannot
    // tell, a voxel occupied a quarter of the time is "empty" by the argmax:
    // trained with the prior's threshold inside its logits, the model learned
    // it away (geometry IoU 24.4 and 21.9 on seeds 1 and 2 against the prior's
    // 26.29). So the threshold is a decision bias, outside the losses.
    decision_bias = register_buffer("decision_bias", torch::zeros({1, config.num_classes, 1, 1, 1}));
    torch::NoGradGuard no_grad;
    auto* last = head[head->size() - 1]->as<nn::Conv3d>();
    last->weight.zero_();
    last->bias.zero_();
  }
}

torch::Tensor OffoccModelImpl::lidar_volume(const ModelInput& input, torch::Tensor& full_resolution) {
  auto current = lidar_branch->forward(input.current, &full_resolution);
  if (lidar_align.is_empty()) return current;
  std::vector<torch::Tensor> previous;
  {
    // Previous frames only feed the alignment: no gradient through them
    // (as BEVDet4D), a quarter of the backward cost.
    torch::NoGradGuard no_grad;
    for (const auto& frame : input.previous) previous.push_back(lidar_branch->forward(frame));
  }
  return lidar_align->forward(current, previous, input.warp);
}

torch::Tensor OffoccModelImpl::camera_volume(const ModelInput& input, torch::Tensor& depth_logits) {
  auto [current, depth] = camera_branch->forward(input.current);
  depth_logits = depth;
  if (camera_align.is_empty()) return current;
  std::vector<torch::Tensor> previous;
  {
    torch::NoGradGuard no_grad;
    for (const auto& frame : input.previous) previous.push_back(camera_branch->forward(frame).first);
  }
  return camera_align->forward(current, previous, input.warp);
}

ModelOutput OffoccModelImpl::forward(const ModelInput& input) {
  ModelOutput out;
  torch::Tensor lidar_full_resolution;
  if (modality_ != Modality::Camera) out.lidar_volume = lidar_volume(input, lidar_full_resolution);
  if (modality_ != Modality::Lidar) out.camera_volume = camera_volume(input, out.depth_logits);
  torch::Tensor fused;
  if (modality_ == Modality::Lidar) {
    fused = out.lidar_volume;
  } else if (modality_ == Modality::Camera) {
    fused = out.camera_volume;
  } else {
    const auto w = torch::sigmoid(gate->forward(torch::cat({out.lidar_volume, out.camera_volume}, 1)));
    fused = w * out.lidar_volume + (1 - w) * out.camera_volume;
  }
  const auto sub = head->forward(fused);  // [B, K·s³, X/s, Y/s, Z/s]
  const int64_t b = sub.size(0), k = config_.num_classes, st = config_.volume_stride;
  const int64_t x = sub.size(2), y = sub.size(3), z = sub.size(4);
  out.logits = sub.view({b, k, st, st, st, x, y, z}).permute({0, 1, 5, 2, 6, 3, 7, 4}).reshape({b, k, x * st, y * st, z * st});
  if (!lidar_skip.is_empty()) {
    const auto& lidar = input.current.lidar;
    const auto hit = lidar.slice(1, 0, 1);  // [B, 1, X, Y, Z]
    out.logits = out.logits + lidar_skip->forward(torch::cat({lidar, lidar_full_resolution}, 1)) + hit * height_prior[0] +
                 (1 - hit) * height_prior[1];
  }
  if (ego_prior.defined()) out.logits = config_.camera_correction_gain * out.logits + ego_prior;
  return out;
}

torch::Tensor OffoccModelImpl::labels(const torch::Tensor& logits) const {
  return (decision_bias.defined() ? logits + decision_bias : logits).argmax(1);
}

}  // namespace wildocc
