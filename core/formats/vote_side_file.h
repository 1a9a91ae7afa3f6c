#pragma once
// The pipeline's per-scan vote side file, NNNNNN_vote.npz beside NNNNNN.npy:
// for each row of the generated grid (occupied voxels in C order), the KNN
// vote's confidence (winning votes / k) and the distance to the nearest point.
#include <cstdint>
#include <filesystem>
#include <vector>

#include "core/grid/occupancy_grid.h"

namespace wildocc {

struct VoteSideFile {
  std::vector<uint32_t> rows;  // linear index of each row (ascending)
  std::vector<float> confidence, nearest_distance;
  // The row of a voxel, or -1 when it has none.
  long row_of(uint32_t voxel) const;
};

// NNNNNN_vote.npz for NNNNNN.npy.
std::filesystem::path vote_side_file_of(const std::filesystem::path& grid_file);

// Reads the side file of `generated` (the pipeline's grid, whose occupied
// voxels are its rows). Throws DataError naming the file when an array is
// missing, is not little-endian float32 of one dimension, or its length is not
// the grid's number of occupied voxels.
VoteSideFile read_vote_side_file(const std::filesystem::path& file, const OccupancyGrid& generated);

}  // namespace wildocc
