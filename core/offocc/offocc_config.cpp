#include "core/offocc/offocc_config.h"

#include <nlohmann/json.hpp>
#include <stdexcept>

namespace wildocc {

OffoccConfig OffoccConfig::tiny() {
  OffoccConfig c;
  c.lr = 1e-3;  // few steps on a CPU: a larger step than the paper's 3e-4 (paper config)
  c.epochs = 6;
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
  X(temporal) X(temporal_frames) X(temporal_spacing) X(lambda_distill) X(depth_weight) X(lovasz_weight) X(lr)   \
  X(weight_decay) X(epochs) X(batch)

std::string OffoccConfig::to_json() const {
  nlohmann::json j;
#define X(f) j[#f] = f;
  WILDOCC_OFFOCC_FIELDS(X)
#undef X
  return j.dump(2);
}

OffoccConfig OffoccConfig::from_json(const std::string& text) {
  const auto j = nlohmann::json::parse(text);
  OffoccConfig c;
#define X(f) \
  if (j.contains(#f)) j.at(#f).get_to(c.f);
  WILDOCC_OFFOCC_FIELDS(X)
#undef X
  return c;
}

}  // namespace wildocc
