#include "core/offocc/offocc_config.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace wildocc {

OffoccConfig OffoccConfig::tiny() {
  OffoccConfig c;
  c.lr = 1e-3;  // few steps on a CPU: a larger step than the paper's 3e-4 (paper config)
  c.epochs = 6;
  // Full class weights made the LiDAR model predict 1.7× the truth's occupied
  // voxels (50.8 geometry IoU); power 0.5 gave 67.2 (docs/offocc.md).
  c.class_weight_power = 0.5;
  return c;
}

OffoccConfig OffoccConfig::paper() {
  OffoccConfig c;
  c.name = "paper";
  c.resnet_depth = 101;
  c.resnet_width = 64;
  c.image_height = 896;
  c.image_width = 1600;
  c.fpn_channels = 256;
  c.context_channels = 80;
  c.depth_step = 0.5;
  c.voxel_channels = 64;
  c.epochs = 20;
  c.batch = 4;
  return c;
}

OffoccConfig OffoccConfig::named(const std::string& name) {
  if (name == "tiny") return tiny();
  if (name == "paper") return paper();
  throw std::invalid_argument("unknown OFFOcc config '" + name + "': expected tiny or paper");
}

#define WILDOCC_OFFOCC_FIELDS(X)                                                                                  \
  X(name) X(grid) X(volume_stride) X(num_classes) X(resnet_depth) X(resnet_width) X(image_height) X(image_width) \
  X(fpn_channels) X(context_channels) X(depth_min) X(depth_max) X(depth_step) X(sweeps) X(voxel_channels)       \
  X(lidar_skip) X(learned_copy_start) X(camera_ego_prior) X(camera_depth_prior) X(camera_learn_depth) X(camera_correction_gain)                                                       \
  X(temporal) X(temporal_frames) X(temporal_spacing) X(lambda_distill) X(depth_weight) X(lovasz_weight) X(lr)   \
  X(class_weight_power)   \
  X(weight_decay) X(epochs) X(batch)

std::string OffoccConfig::to_json() const {
  nlohmann::json j;
#define X(f) j[#f] = f;
  WILDOCC_OFFOCC_FIELDS(X)
#undef X
  return j.dump(2);
}

namespace {
void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("OFFOcc config: " + what);
}

// Every size the network allocates from, bounded before a tensor is made: a
// checkpoint.json is input like any other file.
void check_sizes(const OffoccConfig& c) {
  for (int extent : c.grid) require(extent >= 1 && extent <= 1024, "grid extents must be 1–1024 voxels");
  require(c.volume_stride >= 1 && c.volume_stride <= 16, "volume_stride must be 1–16");
  for (int extent : c.volume()) require(extent >= 1, "grid / volume_stride must be at least 1 voxel along each axis");
  require(c.num_classes >= 2 && c.num_classes <= 256, "num_classes must be 2–256");
  require(c.resnet_depth == 18 || c.resnet_depth == 50 || c.resnet_depth == 101, "resnet_depth must be 18, 50 or 101");
  require(c.resnet_width >= 1 && c.resnet_width <= 256, "resnet_width must be 1–256");
  require(c.image_height >= 8 && c.image_height <= 4096 && c.image_width >= 8 && c.image_width <= 4096,
          "image_height and image_width must be 8–4096 pixels");
  for (int channels : {c.fpn_channels, c.context_channels, c.voxel_channels})
    require(channels >= 1 && channels <= 1024, "fpn_channels, context_channels and voxel_channels must be 1–1024");
  require(std::isfinite(c.depth_min) && std::isfinite(c.depth_max) && c.depth_step > 0 && c.depth_max > c.depth_min,
          "depth_min < depth_max and depth_step > 0");
  require((c.depth_max - c.depth_min) / c.depth_step <= 1024, "at most 1024 depth bins");
  require(c.depth_bins() >= 1, "at least one depth bin");
  require(c.camera_learn_depth || c.camera_depth_prior, "camera_learn_depth false needs camera_depth_prior");
  require(std::isfinite(c.camera_correction_gain) && c.camera_correction_gain > 0 && c.camera_correction_gain <= 1000,
          "camera_correction_gain must be in (0, 1000]");
  require(c.sweeps >= 1 && c.sweeps <= 64, "sweeps must be 1–64");
  require(c.temporal_frames >= 0 && c.temporal_frames <= 16 && c.temporal_spacing >= 0 && c.temporal_spacing <= 1000,
          "temporal_frames must be 0–16 and temporal_spacing 0–1000");
  require(std::isfinite(c.class_weight_power) && c.class_weight_power >= 0 && c.class_weight_power <= 4, "class_weight_power must be 0–4");
  require(c.epochs >= 0 && c.epochs <= 100000 && c.batch >= 1 && c.batch <= 1024, "epochs 0–100000, batch 1–1024");
}
}  // namespace

OffoccConfig OffoccConfig::from_json(const std::string& text) {
  const auto j = nlohmann::json::parse(text);
  OffoccConfig c;
  c.lidar_skip = false;        // checkpoints from before the skip have no such field, nor its weights
  c.camera_ego_prior = false;  // nor those from before the camera's prior
  c.camera_depth_prior = false;  // nor its depth prior
#define X(f) \
  if (j.contains(#f)) j.at(#f).get_to(c.f);
  WILDOCC_OFFOCC_FIELDS(X)
#undef X
  check_sizes(c);
  return c;
}

}  // namespace wildocc
