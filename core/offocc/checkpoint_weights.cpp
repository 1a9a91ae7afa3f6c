#include "core/offocc/checkpoint_weights.h"

#include "core/offocc/checkpoint_set.h"
#include "core/offocc/offocc_engine.h"

namespace wildocc {
namespace fs = std::filesystem;

namespace {
std::string shape_text(c10::IntArrayRef sizes) {
  std::string text = "[";
  for (size_t n = 0; n < sizes.size(); ++n) text += (n ? ", " : "") + std::to_string(sizes[n]);
  return text + "]";
}
}  // namespace

size_t copy_matching(torch::nn::Module& from, torch::nn::Module& to) {
  torch::NoGradGuard no_grad;
  size_t copied = 0;
  const auto src_params = from.named_parameters(), src_buffers = from.named_buffers();
  for (auto& p : to.named_parameters())
    if (const auto* s = src_params.find(p.key()); s && s->sizes() == p.value().sizes()) p.value().copy_(*s), ++copied;
  for (auto& p : to.named_buffers())
    if (const auto* s = src_buffers.find(p.key()); s && s->sizes() == p.value().sizes()) p.value().copy_(*s), ++copied;
  return copied;
}

// torch::load gives a parameter the file's tensor whatever its shape, so the
// weights of another network (a checkpoint.json whose num_classes was
// changed) loaded, and the first forward threw from deep in LibTorch
// (fuzz_checkpoint_json, F13). Every parameter and buffer keeps the shape the
// config's network gives it, or the file is refused.
void load_weights_of_this_network(OffoccModel& model, const fs::path& file) {
  std::vector<std::pair<std::string, std::vector<int64_t>>> shapes;
  for (const auto& p : model->named_parameters()) shapes.emplace_back(p.key(), p.value().sizes().vec());
  for (const auto& b : model->named_buffers()) shapes.emplace_back(b.key(), b.value().sizes().vec());
  load_torch_file(model, file);
  const auto parameters = model->named_parameters();
  const auto buffers = model->named_buffers();
  for (const auto& [name, shape] : shapes) {
    const torch::Tensor* loaded = parameters.find(name);
    if (!loaded) loaded = buffers.find(name);
    if (!loaded || loaded->sizes() != c10::IntArrayRef(shape))
      throw DataError(file, "holds the weights of another network than checkpoint.json's config: " + name + " is " +
                                (loaded ? shape_text(loaded->sizes()) : std::string("missing")) + ", the config's network has " +
                                shape_text(shape));
  }
}

LoadedCheckpoint load_checkpoint(const fs::path& dir, torch::Device device) {
  const fs::path meta = dir / "checkpoint.json";
  if (!fs::exists(meta)) throw DataError(dir, "not an OFFOcc checkpoint (no checkpoint.json)");
  LoadedCheckpoint l;
  try {
    l.meta = nlohmann::json::parse(read_file(meta));
    l.config = OffoccConfig::from_json(l.meta.at("config").dump());
    l.modality = parse_modality(l.meta.at("modality"));
    l.epoch = l.meta.value("epoch", 0);
    l.best_miou = l.meta.value("best_val_miou", 0.0);
  } catch (const std::exception& e) {
    throw DataError(meta, e.what());
  }
  l.model = OffoccModel(l.config, static_cast<Modality>(l.modality));
  load_weights_of_this_network(l.model, committed_checkpoint_file(dir, "model.pt", l.meta));
  l.model->to(device);
  return l;
}

}  // namespace wildocc
