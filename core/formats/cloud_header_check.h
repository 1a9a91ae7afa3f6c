#pragma once
// What PCL 1.13's readers may be given. Debian's PCL keeps its assert(false)
// in PLYReader and dereferences null in PCDReader on headers it does not
// expect (tests/fuzz/findings/fuzz_ply_*, fuzz_pcd), so every PLY and PCD
// header is checked here first, strictly: only the shapes of file this
// project, CloudCompare, MeshLab and PCL itself write pass, and a binary
// body must be as long as its header says.
#include <filesystem>

namespace wildocc {

// Throws DataError naming the file and the first thing wrong.
void check_ply_header(const std::filesystem::path& file, bool mesh);
void check_pcd_header(const std::filesystem::path& file);

}  // namespace wildocc
