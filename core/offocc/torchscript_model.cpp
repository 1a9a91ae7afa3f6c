#include <ATen/Parallel.h>
#include <torch/script.h>

#include "core/common/thread_budget.h"
#include "core/offocc/torchscript_model.h"

#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <thread>
#include <nlohmann/json.hpp>

#include "core/common/atomic_file.h"
#include "core/common/error.h"
#include "core/common/folder_lock.h"
#include "core/formats/labels_folder.h"
#include "core/common/progress.h"
#include "core/formats/occupancy_io.h"
#include "core/pipeline/generate.h"
#include "core/rellis/layout.h"
#include "core/rellis/sequence.h"

namespace wildocc {
namespace fs = std::filesystem;

InferReport infer_torchscript(const fs::path& model_file, const DataSource& source, const fs::path& out, Progress& progress,
                              int threads) {
  at::set_num_threads(threads > 0 ? threads : thread_budget());
  OffoccConfig config;
  config.temporal = false;
  const fs::path meta = fs::path(model_file).replace_extension(".json");
  if (fs::exists(meta)) {
    try {
      const auto j = nlohmann::json::parse(read_file(meta));
      // Whole numbers only: a float past int's range converted as it is is undefined behaviour.
      const auto whole = [&](const char* key, int& field) {
        if (!j.contains(key)) return;
        if (!j[key].is_number_integer() || j[key].get<int64_t>() < INT32_MIN || j[key].get<int64_t>() > INT32_MAX)
          throw std::invalid_argument(std::string(key) + " must be a whole number");
        field = static_cast<int>(j[key].get<int64_t>());
      };
      whole("image_height", config.image_height);
      whole("image_width", config.image_width);
      whole("sweeps", config.sweeps);
    } catch (const std::exception& e) {
      throw DataError(meta, e.what());
    }
    // The sizes of the tensors made for the model: bounded before any allocation.
    // At least 8: the depth target is made at 1/8 of the image (an image 5
    // pixels wide had none, and OpenCV threw from a worker:
    // tests/fuzz/corpus/fuzz_torchscript_json/regression-narrow-image-592fbdcd).
    if (config.image_height < 8 || config.image_height > 4096 || config.image_width < 8 || config.image_width > 4096)
      throw DataError(meta, "image_height and image_width must be 8–4096 pixels");
    if (config.sweeps < 1 || config.sweeps > 64) throw DataError(meta, "sweeps must be 1–64");
  }
  torch::jit::script::Module module;
  try {
    module = torch::jit::load(model_file.string());
  } catch (const c10::Error& e) {
    throw DataError(model_file, std::string("not a TorchScript model: ") + e.what_without_backtrace());
  } catch (const std::exception& e) {
    throw DataError(model_file, std::string("not a TorchScript model: ") + e.what());
  }
  module.eval();
  torch::NoGradGuard no_grad;
  const GridSpec grid = GridSpec::paper_default();
  DataSource unlabelled = source;
  unlabelled.labels.reset();
  const OffoccDataset data({unlabelled}, config, grid);
  fs::create_directories(out);
  const FolderLock lock = FolderLock::acquire(out, "wildocc infer");  // one writer per folder (output_folder.h)
  record_labels_folder(out, OccupancyFormat::WildOcc, grid);
  InferReport r;
  double ms = 0;
  const auto g = config.grid;
  progress.begin("infer (TorchScript)", data.size());
  for (size_t i = 0; i < data.size(); ++i) {
    progress.check_cancelled();
    const OffoccSample s = data.get(i, false);
    const auto lidar = torch::from_blob(const_cast<float*>(s.current.lidar.data()), {1, 4, g[0], g[1], g[2]}).clone();
    const auto image =
        torch::from_blob(const_cast<float*>(s.current.image.data()), {1, 3, config.image_height, config.image_width}).clone();
    const auto start = std::chrono::steady_clock::now();
    torch::Tensor logits;
    try {
      logits = module.forward({lidar, image}).toTensor();
    } catch (const c10::Error& e) {
      throw DataError(model_file, std::string("the model failed on scan ") + std::to_string(i) + ": " + e.what_without_backtrace());
    }
    ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (logits.dim() != 5 || logits.size(0) != 1 || logits.size(1) < 2 || logits.size(2) != g[0] || logits.size(3) != g[1] ||
        logits.size(4) != g[2])
      throw DataError(model_file, "the model returned a tensor of shape " + std::string(logits.sizes().vec().empty() ? "[]" : "") +
                                      c10::str(logits.sizes()) + ", expected [1, K, " + std::to_string(g[0]) + ", " +
                                      std::to_string(g[1]) + ", " + std::to_string(g[2]) + "]");
    const auto labels = logits.argmax(1).squeeze(0).to(torch::kByte).contiguous();
    write_prediction(out, data, i, grid, labels.data_ptr<uint8_t>());
    ++r.scans;
    progress.advance(i + 1);
  }
  progress.end();
  r.mean_ms = r.scans ? ms / r.scans : 0;
  r.peak_rss_gb = peak_rss_gb();
  return r;
}

}  // namespace wildocc
