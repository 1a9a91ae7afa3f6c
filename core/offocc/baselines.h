#pragma once
// The trivial baselines OFFOcc must beat: every voxel empty, and per height
// layer the most frequent label of the training ground truth (empty included).
#include <filesystem>
#include <vector>

#include "core/grid/grid_spec.h"
#include "core/offocc/dataset.h"

namespace wildocc {

// The most frequent label of each z layer over the sources' labels.
std::vector<uint8_t> per_height_majority(const std::vector<DataSource>& train, const GridSpec& grid);
// Writes OUT/NNNNNN.npy for every scan of `source` (its split if given):
// `layers` empty → all empty, else voxel (i, j, k) takes layers[k].
size_t write_baseline(const DataSource& source, const std::vector<uint8_t>& layers, const GridSpec& grid,
                      const std::filesystem::path& out);

}  // namespace wildocc
