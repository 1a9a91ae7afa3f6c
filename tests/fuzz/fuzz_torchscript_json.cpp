// The MODEL.json beside a TorchScript MODEL.pt (core/offocc/torchscript_model.h):
// image_height, image_width, sweeps. MODEL.pt is a real TorchScript module
// (made once with Module::define) whose forward returns zero logits of the
// contract's shape, so every accepted MODEL.json runs a whole inference over
// a one-scan synthetic sequence.
//
// Refusals: wildocc::Error, and c10::Error from LibTorch (a tensor shape
// torch refuses); the engine passes torch's errors on unwrapped.
#include <c10/util/Exception.h>
#include <torch/script.h>

#include "core/common/progress.h"
#include "core/offocc/dataset.h"
#include "core/offocc/torchscript_model.h"
#include "tests/fuzz/fuzz_support.h"
#include "tests/fuzz/offocc_fixture.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace wildocc;
  namespace fs = std::filesystem;
  static const fs::path model = [] {
    const fs::path file = fuzz::fresh_dir("torchscript") / "MODEL.pt";
    torch::jit::Module m("FuzzOccupancy");
    m.define(R"(
def forward(self, lidar, image):
    return torch.zeros([1, 9, lidar.size(2), lidar.size(3), lidar.size(4)])
)");
    m.save(file.string());
    return file;
  }();
  static DataSource source = [] {
    DataSource s;
    s.sequence = fuzz::offocc_sequence();
    s.name = s.sequence.filename().string();
    return s;
  }();
  fuzz::write_bytes(fs::path(model).replace_extension(".json"), fuzz::as_view(data, size));
  const fs::path out = fuzz::scratch() / "torchscript-out";
  try {
    SilentProgress progress;
    const InferReport r = infer_torchscript(model, source, out, progress, 1);
    if (r.scans != 1) __builtin_trap();  // the sequence's one scan has an image
  } catch (const wildocc::Error&) {
  } catch (const c10::Error&) {
  }
  return 0;
}
