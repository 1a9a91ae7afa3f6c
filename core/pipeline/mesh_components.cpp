#include "core/pipeline/mesh_components.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

#include <tbb/parallel_sort.h>

#include <algorithm>
#include <limits>
#include <numeric>

#include "core/common/error.h"

namespace wildocc {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;
namespace PMP = CGAL::Polygon_mesh_processing;

void check_vertex_indices(const TriangleMesh& mesh) {
  for (const auto& f : mesh.faces)
    for (uint32_t v : f)
      if (v >= mesh.vertices.size())
        throw Error("mesh face refers to vertex " + std::to_string(v) + " of " + std::to_string(mesh.vertices.size()));
}

// A CGAL surface mesh whose face i is `mesh.faces[i]`. Orienting the soup
// first splits the vertices where pieces touch only at a point (a trimmed
// Poisson mesh has them), which a halfedge structure cannot hold.
SurfaceMesh as_surface_mesh(const TriangleMesh& mesh) {
  check_vertex_indices(mesh);
  std::vector<Point> points;
  points.reserve(mesh.vertices.size());
  for (const auto& v : mesh.vertices) points.emplace_back(v[0], v[1], v[2]);
  std::vector<std::array<size_t, 3>> polygons;
  polygons.reserve(mesh.faces.size());
  for (const auto& f : mesh.faces) polygons.push_back({f[0], f[1], f[2]});
  PMP::orient_polygon_soup(points, polygons);
  SurfaceMesh out;
  PMP::polygon_soup_to_polygon_mesh(points, polygons, out);
  if (out.number_of_faces() != mesh.faces.size())
    throw Error("mesh of " + std::to_string(mesh.faces.size()) + " faces became " + std::to_string(out.number_of_faces()) +
                " in CGAL (degenerate faces?)");
  return out;
}

// Union-find over faces, the smaller root kept (so each piece's root is its first face).
uint32_t root_of(std::vector<uint32_t>& parent, uint32_t f) {
  while (parent[f] != f) {
    parent[f] = parent[parent[f]];
    f = parent[f];
  }
  return f;
}

void join(std::vector<uint32_t>& parent, uint32_t a, uint32_t b) {
  a = root_of(parent, a);
  b = root_of(parent, b);
  if (a != b) parent[std::max(a, b)] = std::min(a, b);
}

// Pieces numbered in the order their first face comes, then ranked by size
// (largest first, ties in that order).
MeshPieces ranked_pieces(const std::vector<uint32_t>& piece_in_face_order, size_t count) {
  std::vector<size_t> faces_of(count, 0);
  for (uint32_t p : piece_in_face_order) ++faces_of[p];
  std::vector<uint32_t> order(count);
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return faces_of[a] > faces_of[b]; });
  std::vector<uint32_t> rank(count);
  for (uint32_t r = 0; r < count; ++r) rank[order[r]] = r;
  MeshPieces result;
  result.piece_faces.resize(count);
  for (uint32_t r = 0; r < count; ++r) result.piece_faces[r] = faces_of[order[r]];
  result.piece_of_face.resize(piece_in_face_order.size());
  for (size_t f = 0; f < piece_in_face_order.size(); ++f) result.piece_of_face[f] = rank[piece_in_face_order[f]];
  return result;
}

// Joins, for each link, the pieces of a face using each of its vertices.
void join_links(const TriangleMesh& mesh, const VertexLinks& links, std::vector<uint32_t>& parent) {
  if (links.empty()) return;
  constexpr uint32_t kNone = std::numeric_limits<uint32_t>::max();
  std::vector<uint32_t> face_of(mesh.vertices.size(), kNone);
  for (uint32_t f = 0; f < mesh.faces.size(); ++f)
    for (uint32_t v : mesh.faces[f])
      if (face_of[v] == kNone) face_of[v] = f;
  for (const auto& [a, b] : links) {
    if (a >= face_of.size() || b >= face_of.size())
      throw Error("vertex link " + std::to_string(a) + "-" + std::to_string(b) + " outside the mesh's " +
                  std::to_string(face_of.size()) + " vertices");
    if (face_of[a] != kNone && face_of[b] != kNone) join(parent, face_of[a], face_of[b]);
  }
}

}  // namespace

// Our own pass, not CGAL's connected_components: CGAL needs a halfedge mesh,
// and a trimmed Poisson mesh has vertices where pieces touch at a point, so
// the soup must be oriented first. On the 735 k non-ground faces of world
// 101's 400-scan window that took 2.8 s (orient) + 0.8 s (build) + 0.05 s
// (components); sorting the edges here takes about 0.1 s, and gives the same
// pieces (test_mesh_pieces compares the two on a generated mesh).
MeshPieces mesh_pieces(const TriangleMesh& mesh, const VertexLinks& links) {
  if (mesh.faces.empty()) return {};
  check_vertex_indices(mesh);
  if (mesh.faces.size() > std::numeric_limits<uint32_t>::max()) throw Error("mesh has too many faces to split into pieces");
  // Each face's three edges as (lower vertex, higher vertex, face), sorted:
  // faces on one edge are then neighbours in the list.
  std::vector<std::pair<uint64_t, uint32_t>> edges;
  edges.reserve(3 * mesh.faces.size());
  for (size_t f = 0; f < mesh.faces.size(); ++f)
    for (int e = 0; e < 3; ++e) {
      const uint32_t a = mesh.faces[f][static_cast<size_t>(e)], b = mesh.faces[f][static_cast<size_t>((e + 1) % 3)];
      if (a == b) continue;  // a degenerate face's collapsed edge joins nothing
      edges.emplace_back((uint64_t{std::min(a, b)} << 32) | std::max(a, b), static_cast<uint32_t>(f));
    }
  tbb::parallel_sort(edges.begin(), edges.end());
  std::vector<uint32_t> parent(mesh.faces.size());
  std::iota(parent.begin(), parent.end(), 0u);
  for (size_t i = 1; i < edges.size(); ++i)
    if (edges[i].first == edges[i - 1].first) join(parent, edges[i - 1].second, edges[i].second);
  join_links(mesh, links, parent);
  std::vector<uint32_t> piece(mesh.faces.size());
  std::vector<uint32_t> piece_of_root(mesh.faces.size(), std::numeric_limits<uint32_t>::max());
  uint32_t count = 0;
  for (uint32_t f = 0; f < mesh.faces.size(); ++f) {
    const uint32_t r = root_of(parent, f);
    if (piece_of_root[r] == std::numeric_limits<uint32_t>::max()) piece_of_root[r] = count++;
    piece[f] = piece_of_root[r];
  }
  return ranked_pieces(piece, count);
}

MeshPieces mesh_pieces_by_cgal(const TriangleMesh& mesh) {
  if (mesh.faces.empty()) return {};
  SurfaceMesh sm = as_surface_mesh(mesh);
  auto component = sm.add_property_map<SurfaceMesh::Face_index, std::size_t>("f:piece", 0).first;
  const std::size_t count = PMP::connected_components(sm, component);
  // CGAL numbers the pieces in the order their first face is met (face order).
  std::vector<uint32_t> piece(mesh.faces.size());
  for (auto f : sm.faces()) piece[f.idx()] = static_cast<uint32_t>(component[f]);
  return ranked_pieces(piece, count);
}

TriangleMesh without_small_pieces(const TriangleMesh& mesh, size_t min_faces, size_t* removed_pieces,
                                  size_t* removed_faces, const VertexLinks& links) {
  if (removed_pieces) *removed_pieces = 0;
  if (removed_faces) *removed_faces = 0;
  if (min_faces <= 1 || mesh.faces.empty()) return mesh;
  const MeshPieces pieces = mesh_pieces(mesh, links);
  TriangleMesh out;
  std::vector<int64_t> remap(mesh.vertices.size(), -1);
  std::vector<uint8_t> used(mesh.vertices.size(), 0);
  for (size_t f = 0; f < mesh.faces.size(); ++f)
    if (pieces.piece_faces[pieces.piece_of_face[f]] >= min_faces)
      for (uint32_t v : mesh.faces[f]) used[v] = 1;
  for (size_t v = 0; v < mesh.vertices.size(); ++v) {
    if (!used[v]) continue;
    remap[v] = static_cast<int64_t>(out.vertices.size());
    out.vertices.push_back(mesh.vertices[v]);
    if (!mesh.vertex_colors.empty()) out.vertex_colors.push_back(mesh.vertex_colors[v]);
    if (!mesh.vertex_labels.empty()) out.vertex_labels.push_back(mesh.vertex_labels[v]);
  }
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    if (pieces.piece_faces[pieces.piece_of_face[f]] < min_faces) continue;
    const auto& face = mesh.faces[f];
    out.faces.push_back({static_cast<uint32_t>(remap[face[0]]), static_cast<uint32_t>(remap[face[1]]),
                         static_cast<uint32_t>(remap[face[2]])});
  }
  if (removed_pieces)
    *removed_pieces = static_cast<size_t>(std::count_if(pieces.piece_faces.begin(), pieces.piece_faces.end(),
                                                        [&](size_t n) { return n < min_faces; }));
  if (removed_faces) *removed_faces = mesh.faces.size() - out.faces.size();
  return out;
}

size_t self_intersecting_pairs(const TriangleMesh& mesh) {
  if (mesh.faces.empty()) return 0;
  const SurfaceMesh sm = as_surface_mesh(mesh);
  std::vector<std::pair<SurfaceMesh::Face_index, SurfaceMesh::Face_index>> pairs;
  PMP::self_intersections(sm.faces(), sm, std::back_inserter(pairs));
  return pairs.size();
}

}  // namespace wildocc
