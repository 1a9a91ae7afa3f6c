// An OFFOcc checkpoint's checkpoint.json (core/offocc/offocc_engine.h),
// through predict_scan — what the studio calls: the JSON and its config are
// read, the network is built from that config and model.pt loaded into it,
// then scan 0 of a one-scan synthetic sequence is predicted. model.pt holds
// the parameters of the tiny LiDAR model, so only a config whose network has
// `tiny`'s shapes (modality lidar) gets past the load (torch::load itself
// takes any shape: F13, docs/reliability.md).
//
// Refusals: wildocc::Error, and c10::Error from LibTorch (torch::load
// refusing parameters that do not fit the config, an impossible layer); the
// engine passes torch's errors on unwrapped, as every OFFOcc command does.
#include <c10/util/Exception.h>
#include <torch/serialize.h>

#include "core/offocc/model/offocc_model.h"
#include "core/offocc/offocc_config.h"
#include "core/offocc/offocc_engine.h"
#include "tests/fuzz/fuzz_support.h"
#include "tests/fuzz/offocc_fixture.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace wildocc;
  namespace fs = std::filesystem;
  static const fs::path checkpoint = [] {
    const fs::path dir = fuzz::fresh_dir("checkpoint");
    OffoccModel model(OffoccConfig::tiny(), Modality::Lidar);
    torch::save(model, (dir / "model.pt").string());
    return dir;
  }();
  static const fs::path sequence = fuzz::offocc_sequence();
  fuzz::write_bytes(checkpoint / "checkpoint.json", fuzz::as_view(data, size));
  try {
    const OccupancyGrid g = predict_scan(checkpoint, sequence, 0, 1);
    if (g.dims() != GridSpec::paper_default().dims) __builtin_trap();
  } catch (const wildocc::Error&) {
  } catch (const c10::Error&) {
  }
  return 0;
}
