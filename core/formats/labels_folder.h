#pragma once
// What a folder of occupancy grids records of itself, so that the studio,
// `eval` and `train` read it right without a flag: its grid.yaml holds the
// grid (GridSpec::to_yaml) and a `format:` line (e.g. wildocc-v1). `generate`,
// `convert` and `infer` write it.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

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

// The grid a folder's files lie on, as its grid.yaml records it; empty when
// it has none, or when the folder is read as wildocc-v1 (`given` if set, else
// its recorded format): that folder records its own preset and its files read
// into any aligned grid (read_occupancy moves them).
std::optional<GridSpec> recorded_grid(const std::filesystem::path& dir, const std::optional<OccupancyFormat>& given);

// Throws DataError naming DIR/grid.yaml when it records a grid other than
// `requested` (a `--grid` flag, spelled `flag` in the message): the files lie
// on the recorded grid, and reading them on another would misplace every
// voxel (on wildocc-v1 and the paper grid, 100×100×40 both, mirrored in i and
// j without an error). Nothing recorded (or wildocc-v1): nothing to check.
void check_requested_grid(const std::filesystem::path& dir, const std::optional<OccupancyFormat>& given,
                          const GridSpec& requested, const std::string& flag = "--grid");

// Reads a folder's files, which lie on `source`, into `target`: the same grid
// read as is; aligned grids (grid_remap.h) remapped, the target's voxels that
// no source voxel covers set to 255 (nothing is known of them).
class FolderGridReader {
 public:
  // Throws Error when the grids are not aligned.
  FolderGridReader(const GridSpec& source, const GridSpec& target);
  const GridSpec& source() const { return source_; }
  const GridSpec& target() const { return target_; }
  bool remaps() const { return remaps_; }
  // DataError naming the file for a bad file or an occupied voxel with no
  // voxel in the target.
  OccupancyGrid read(const std::filesystem::path& file, OccupancyFormat format, const Ontology& ontology,
                     const OccupancyIoOptions& options = {}) const;

 private:
  GridSpec source_, target_;
  bool remaps_ = false;
  std::vector<size_t> uncovered_;  // target voxels outside the source
};

// The reader of DIR's files into `target`: from the grid DIR's grid.yaml
// records (recorded_grid), else from `target` itself. Throws DataError naming
// DIR/grid.yaml, with both grids, when the recorded grid is not aligned with
// `target` (`purpose` says whose grid it is, e.g. "the model's grid").
FolderGridReader folder_grid_reader(const std::filesystem::path& dir, const std::optional<OccupancyFormat>& given,
                                    const GridSpec& target, const std::string& purpose);

}  // namespace wildocc
