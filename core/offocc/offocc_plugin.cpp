#include "core/offocc/offocc_plugin.h"

#include "core/common/plugin_library.h"

namespace wildocc {

OccupancyGrid predict_scan_in_plugin(const std::filesystem::path& checkpoint, const std::filesystem::path& sequence,
                                     size_t scan, int threads) {
  static const auto entry = reinterpret_cast<PredictScanEntry>(plugin_symbol(kOffoccPlugin, kPredictScanEntry, "wildocc-offocc"));
  OccupancyGrid out;
  entry(checkpoint, sequence, scan, threads, out);
  return out;
}

}  // namespace wildocc
