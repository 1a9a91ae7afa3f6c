#pragma once
// A PLY reader of our own for what the project reads: a vertex element of
// scalar properties and, for meshes, a face element's vertex_indices lists.
// ASCII, binary little- and big-endian; other elements are read past.
//
// Why not PCL's PLYReader, which the project used before: Debian's PCL 1.13
// keeps assert(false) in it and aborted on 5 of 22 538 fuzzed headers
// (findings F4, F6, F8 in docs/reliability.md); a header check in front of it
// fixed those, but PCL's readers are not instrumented, so whatever they
// corrupt shows up later (an ASan allocator check failure in fuzz_pcd after
// 3 606 inputs, CI run of 2026-12-16). This reader checks every count
// against the bytes that are there before it allocates.
#include <array>
#include <cstdint>
#include <filesystem>
#include <vector>

#include "core/formats/point_table.h"

namespace wildocc {

struct PlyContents {
  PointTable vertices;
  std::vector<std::array<uint32_t, 3>> faces;  // every index < vertices.points
};

// Throws DataError naming the file and the first thing wrong. Faces are read
// (triangles only) when `with_faces`, read past otherwise.
PlyContents read_ply(const std::filesystem::path& file, bool with_faces);

}  // namespace wildocc
