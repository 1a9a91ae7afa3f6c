#pragma once
// OFFOcc's inference from a program that does not link LibTorch (the
// studio): the plugin libwildocc_offocc_plugin.so (plugin/, installed by the
// wildocc-offocc package) is loaded at the first call.
#include <cstddef>
#include <filesystem>

#include "core/grid/occupancy_grid.h"

namespace wildocc {

using PredictScanEntry = void (*)(const std::filesystem::path& checkpoint, const std::filesystem::path& sequence,
                                  size_t scan, int threads, OccupancyGrid& out);
inline constexpr const char* kOffoccPlugin = "libwildocc_offocc_plugin.so";
inline constexpr const char* kPredictScanEntry = "wildocc_offocc_predict_scan";

// predict_scan (offocc_engine.h) through the plugin; throws Error when the
// plugin is not there (naming the folders looked in) and what predict_scan
// throws.
OccupancyGrid predict_scan_in_plugin(const std::filesystem::path& checkpoint, const std::filesystem::path& sequence,
                                     size_t scan, int threads = 0);

}  // namespace wildocc
