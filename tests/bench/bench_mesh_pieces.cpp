// bench_mesh_pieces MESH.ply...: the connected pieces of each mesh
// (core/pipeline/mesh_components.h; ours and CGAL's) by size, the share of faces in
// small pieces, the self-intersecting face pairs, and the time of each count.
// Used on `wildocc generate --save-intermediate` meshes (issue 16, item 4).
#include <chrono>
#include <cstdio>
#include <exception>
#include <string>

#include "core/formats/cloud_io.h"
#include "core/pipeline/mesh_components.h"

namespace {

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

void report(const std::string& file) {
  const wildocc::TriangleMesh mesh = wildocc::read_mesh(file);
  auto t = std::chrono::steady_clock::now();
  const wildocc::MeshPieces pieces = wildocc::mesh_pieces(mesh);
  const double pieces_s = seconds_since(t);
  t = std::chrono::steady_clock::now();
  const wildocc::MeshPieces by_cgal = wildocc::mesh_pieces_by_cgal(mesh);
  const double cgal_s = seconds_since(t);
  // Buckets by faces: 1, 2-9, 10-49, 50-199, 200-999, >= 1000.
  const size_t edges[] = {1, 2, 10, 50, 200, 1000, static_cast<size_t>(-1)};
  size_t count[6] = {}, faces[6] = {};
  for (size_t n : pieces.piece_faces)
    for (int b = 0; b < 6; ++b)
      if (n >= edges[b] && n < edges[b + 1]) {
        ++count[b];
        faces[b] += n;
      }
  t = std::chrono::steady_clock::now();
  const size_t pairs = wildocc::self_intersecting_pairs(mesh);
  const double pairs_s = seconds_since(t);
  std::printf("%s: %zu faces, %zu pieces (%.3f s; CGAL's connected_components %.3f s, %s); largest %zu faces; "
              "self-intersecting pairs %zu (%.2f s)\n",
              file.c_str(), mesh.faces.size(), pieces.piece_faces.size(), pieces_s, cgal_s,
              by_cgal.piece_of_face == pieces.piece_of_face ? "the same pieces" : "OTHER PIECES",
              pieces.piece_faces.empty() ? 0 : pieces.piece_faces[0], pairs, pairs_s);
  const char* names[] = {"1", "2-9", "10-49", "50-199", "200-999", ">=1000"};
  for (int b = 0; b < 6; ++b)
    std::printf("  pieces of %-8s faces: %7zu pieces, %9zu faces (%5.2f %%)\n", names[b], count[b], faces[b],
                mesh.faces.empty() ? 0.0 : 100.0 * static_cast<double>(faces[b]) / static_cast<double>(mesh.faces.size()));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench_mesh_pieces MESH.ply...\n");
    return 2;
  }
  try {
    for (int i = 1; i < argc; ++i) report(argv[i]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
