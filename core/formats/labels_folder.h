#pragma once
// What a folder of occupancy grids records of itself, so that the studio,
// `eval` and `train` read it right without a flag: its grid.yaml holds the
// grid (GridSpec::to_yaml) and a `format:` line (e.g. wildocc-v1). `generate`,
// `convert` and `infer` write it.
#include <filesystem>
#include <optional>

#include "core/formats/occupancy_io.h"

namespace wildocc {

struct LabelsFolder {
  std::optional<OccupancyFormat> format;  // empty: not recorded (tell by the extension)
  std::optional<GridSpec> grid;           // empty: no grid.yaml
};

inline constexpr const char* kLabelsFolderFile = "grid.yaml";

// Throws DataError naming grid.yaml when it exists but is malformed or names
// an unknown format.
LabelsFolder read_labels_folder(const std::filesystem::path& dir);
// Atomic. The grid recorded for wildocc-v1 is always its own preset.
void record_labels_folder(const std::filesystem::path& dir, OccupancyFormat format, const GridSpec& grid);
// The same, unless DIR/grid.yaml holds those bytes already; returns whether
// it wrote. The parts of a sharded `generate` share one folder and each used
// to rewrite it: now the first writes it and the others find it done (parts
// that start together may each write it once, the same bytes, atomically).
bool record_labels_folder_unless_same(const std::filesystem::path& dir, OccupancyFormat format, const GridSpec& grid);

// `given` (a flag) if set, else the folder's recorded format, else empty.
std::optional<OccupancyFormat> folder_format(const std::filesystem::path& dir, const std::optional<OccupancyFormat>& given);

}  // namespace wildocc
