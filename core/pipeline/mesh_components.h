#pragma once
// Connected pieces of a reconstructed mesh: after trimming, a Poisson mesh
// can keep small pieces cut off from every larger surface; issue 16 counts
// them and measures dropping them (docs/ground-truth-pipeline.md, "Small
// mesh pieces").
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/formats/cloud_io.h"

namespace wildocc {

// Vertex pairs counted as joining their pieces besides the faces' shared
// edges: a tiled mesh's tiles share no vertex, so a piece a seam cuts would
// be two (SurfaceResult::seam_links).
using VertexLinks = std::vector<std::array<uint32_t, 2>>;

struct MeshPieces {
  // Faces of each piece (faces joined through a shared edge), largest first.
  std::vector<size_t> piece_faces;
  // For every face of the mesh, the index of its piece in `piece_faces`.
  std::vector<uint32_t> piece_of_face;
};

// The mesh's pieces. Orientation does not matter; faces that share only a
// vertex are in different pieces, all the faces on one edge in one. Deterministic: ties in size keep the
// order of each piece's first face. Each link joins the pieces of a face using each of its two vertices.
MeshPieces mesh_pieces(const TriangleMesh& mesh, const VertexLinks& links = {});

// The same through CGAL's Polygon_mesh_processing::connected_components (the
// soup oriented first): 30x slower, kept as the check on mesh_pieces.
MeshPieces mesh_pieces_by_cgal(const TriangleMesh& mesh);

// The mesh without the pieces of fewer than `min_faces` faces (vertices no
// face uses any more dropped, the others in their order), pieces joined
// through `links` too. `removed_pieces` and `removed_faces`, when given, say
// what went.
TriangleMesh without_small_pieces(const TriangleMesh& mesh, size_t min_faces,
                                  size_t* removed_pieces = nullptr, size_t* removed_faces = nullptr,
                                  const VertexLinks& links = {});

// Pairs of faces that intersect other than through a shared edge or vertex
// (CGAL's self_intersections); slow on large meshes — a measurement, not a stage.
size_t self_intersecting_pairs(const TriangleMesh& mesh);

}  // namespace wildocc
