#pragma once
// poses.txt: one line per scan, 12 numbers, row-major 3×4 [R|t], scan frame →
// sequence map frame (SPEC §1).
#include <Eigen/Geometry>
#include <filesystem>
#include <vector>

namespace wildocc {

using Poses = std::vector<Eigen::Isometry3d, Eigen::aligned_allocator<Eigen::Isometry3d>>;

// Throws DataError naming the file and line for a line without exactly 12
// finite numbers.
Poses read_poses(const std::filesystem::path& file);
// `final_newline` false writes the file as the release's lidar_poses zip has it.
void write_poses(const std::filesystem::path& file, const Poses& poses, bool final_newline = true);

// Length of the path through the pose origins, in metres.
double trajectory_length(const Poses& poses);

}  // namespace wildocc
