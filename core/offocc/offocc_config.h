#pragma once
// OFFOcc's hyper-parameters (paper §IV, SPEC §6), without torch: the CLI,
// checkpoints and the studio read it. `paper` is the paper's setting for GPU
// users; `tiny` trains on a synthetic sequence on 2 CPU cores.
#include <array>
#include <string>

namespace wildocc {

struct OffoccConfig {
  std::string name = "tiny";
  std::array<int, 3> grid{100, 100, 40};  // output voxels (x, y, z), GridSpec::dims
  int volume_stride = 2;                  // feature volume = grid / stride
  int num_classes = 9;                    // 0 empty, 1–8 WildOcc classes
  // Camera branch
  int resnet_depth = 18;                  // 18, 50 or 101
  int resnet_width = 16;                  // stem channels (torchvision: 64)
  int image_height = 96, image_width = 160;
  int fpn_channels = 32;                  // FPN output, stride 8
  int context_channels = 16;              // LSS context features
  double depth_min = 2.0, depth_max = 58.0, depth_step = 2.0;  // bins (OpenOccupancy: 0.5 m)
  // LiDAR branch
  int sweeps = 10;
  int voxel_channels = 16;                // C of both volumes
  bool lidar_skip = true;                 // full-resolution LiDAR path to the logits (docs/offocc.md)
  bool learned_copy_start = true;         // its per-layer offsets start at the training labels' log-frequencies
  bool camera_ego_prior = true;           // camera model: per-voxel logit offsets that start as the ego prior (docs/offocc.md)
  bool camera_depth_prior = false;        // camera branch: per-pixel depth-bin offsets started at the training depths' distribution
  bool camera_learn_depth = true;         // false: the lift uses that distribution as it started (needs camera_depth_prior)
  double camera_correction_gain = 1.0;    // camera model with the ego prior: logits = prior + gain · head (docs/offocc.md)
  // Spatio-temporal alignment
  bool temporal = true;
  int temporal_frames = 3;                // k previous frames
  int temporal_spacing = 5;               // scans between them: 0.5 s at 10 Hz
  // Losses and optimisation
  double lambda_distill = 0.8;
  double depth_weight = 1.0;
  double lovasz_weight = 1.0;
  double class_weight_power = 1.0;        // cross-entropy class weights (1/ln(1.02+f))^power; 0: unweighted
  double lr = 3e-4, weight_decay = 0.01;
  int epochs = 20, batch = 4;

  int depth_bins() const { return static_cast<int>((depth_max - depth_min) / depth_step); }
  int feature_height() const { return image_height / 8; }
  int feature_width() const { return image_width / 8; }
  std::array<int, 3> volume() const { return {grid[0] / volume_stride, grid[1] / volume_stride, grid[2] / volume_stride}; }
  int volume_voxels() const { return volume()[0] * volume()[1] * volume()[2]; }

  static OffoccConfig tiny();
  static OffoccConfig paper();
  static OffoccConfig named(const std::string& name);  // throws Error for an unknown name
  std::string to_json() const;
  static OffoccConfig from_json(const std::string& json);
};

}  // namespace wildocc
