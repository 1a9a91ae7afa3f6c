#pragma once
// Conversion of one grid file, or a folder of them, between occupancy formats.
#include <filesystem>
#include <optional>

#include "core/formats/occupancy_io.h"

namespace wildocc {

class Progress;

struct OccupancyConversion {
  std::optional<OccupancyFormat> from, to;  // empty: from the file extension
  GridSpec grid;
  OccupancyIoOptions options;
};

// Returns the number of grids converted. A folder converts every file of the
// input format into OUT (created), keeping the stems, holding OUT's
// FolderLock (FolderBusy when another writer has it). Throws DataError on the
// first bad file, naming it; files converted before it stay written.
size_t convert_occupancy(const std::filesystem::path& in, const std::filesystem::path& out,
                         const OccupancyConversion& conversion, const Ontology& ontology, Progress& progress);

// ".npy", ".npz", ".label", ".ply", ".pcd".
std::string format_extension(OccupancyFormat format);

}  // namespace wildocc
