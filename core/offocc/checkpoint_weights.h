#pragma once
// The LibTorch side of an OFFOcc checkpoint: reading and writing model.pt and
// optimizer.pt, and loading a checkpoint folder into a network of its own
// config (checkpoint_set.h says how the three files are committed together).
// Torch is included here: only the engine's own sources include this header.
#include <torch/torch.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/common/atomic_file.h"
#include "core/common/error.h"
#include "core/offocc/model/offocc_model.h"
#include "core/offocc/offocc_config.h"

namespace wildocc {

// The weight files of one checkpoint, committed with checkpoint.json as one set.
inline const std::vector<std::string> kWeightFiles = {"model.pt", "optimizer.pt"};

// Parameters and buffers of `from` copied into `to` where name and shape agree;
// how many were copied.
size_t copy_matching(torch::nn::Module& from, torch::nn::Module& to);

// torch::load with LibTorch's error (whose text carries its whole C++
// backtrace) turned into one DataError line naming the file.
template <typename T>
void load_torch_file(T& object, const std::filesystem::path& file) {
  try {
    torch::load(object, file.string());
  } catch (const c10::Error& e) {
    throw DataError(file, std::string("not a LibTorch archive of this model: ") + e.what_without_backtrace());
  }
}

// Loads `file` into `model`, refusing a file whose tensors have other shapes
// than the network of the model's config.
void load_weights_of_this_network(OffoccModel& model, const std::filesystem::path& file);

struct LoadedCheckpoint {
  OffoccConfig config;
  int modality = 0;
  int epoch = 0;
  double best_miou = 0;
  OffoccModel model{nullptr};
  nlohmann::json meta;  // checkpoint.json
};

// A checkpoint folder's network, built from its checkpoint.json's config and
// loaded with its committed model.pt, on `device`. Throws DataError.
LoadedCheckpoint load_checkpoint(const std::filesystem::path& dir, torch::Device device);

// torch::save through write_file_atomically: fsynced, and a failed write
// (disk full) leaves the previous file as it was.
template <typename T>
void save_atomically(const T& object, const std::filesystem::path& file) {
  write_file_atomically(file, [&](const std::filesystem::path& tmp) {
    try {
      torch::save(object, tmp.string());
    } catch (const c10::Error& e) {
      throw DataError(tmp, e.what_without_backtrace());
    }
  });
}

}  // namespace wildocc
