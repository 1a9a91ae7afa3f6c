// The OFFOcc plugin: inference on one scan, built with LibTorch as its own
// shared library so that the studio maps LibTorch (0.55 s of loading, 286
// libraries: docs/cli.md, Start-up) only when someone runs OFFOcc in it, not
// at every start (core/offocc/offocc_plugin.h loads it).
#include "core/offocc/offocc_engine.h"
#include "core/offocc/offocc_plugin.h"

extern "C" __attribute__((visibility("default"))) void wildocc_offocc_predict_scan(const std::filesystem::path& checkpoint,
                                                                                  const std::filesystem::path& sequence,
                                                                                  size_t scan, int threads,
                                                                                  wildocc::OccupancyGrid& out) {
  out = wildocc::predict_scan(checkpoint, sequence, scan, threads);
}
static_assert(std::is_same_v<decltype(&wildocc_offocc_predict_scan), wildocc::PredictScanEntry>);
