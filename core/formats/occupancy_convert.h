#pragma once
// Conversion of one grid file, or a folder of them, between occupancy formats.
#include <filesystem>
#include <optional>

#include "core/formats/occupancy_io.h"

namespace wildocc {

class Progress;

struct OccupancyConversion {
  std::optional<OccupancyFormat> from, to;  // empty: from the file extension
  // The grid the input lies on (--grid). A folder whose grid.yaml records a
  // grid is read on that one, and a `grid` naming another is refused (a
  // wildocc-v1 folder records its own preset: its files read into `grid`).
  // Empty: the recorded grid, else the paper grid.
  std::optional<GridSpec> grid;
  OccupancyIoOptions options;
  // The grid written (--to-grid); empty: the input's. The input's voxels are
  // moved into it when the two are aligned (grid_remap.h; voxels it has that
  // the input lacks are 255), and the conversion is refused when they are not.
  std::optional<GridSpec> to_grid;
};

// Returns the number of grids converted. A folder converts every file of the
// input format into OUT (created), keeping the stems, holding OUT's
// FolderLock (FolderBusy when another writer has it), and records the grid
// written in OUT's grid.yaml. Throws DataError on the first bad file, naming
// it; files converted before it stay written.
size_t convert_occupancy(const std::filesystem::path& in, const std::filesystem::path& out,
                         const OccupancyConversion& conversion, const Ontology& ontology, Progress& progress);

// ".npy", ".npz", ".label", ".ply", ".pcd".
std::string format_extension(OccupancyFormat format);

}  // namespace wildocc
