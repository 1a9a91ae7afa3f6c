// Tiled meshes across their seams (issue 35, item 6). Each tile's surface is
// a Poisson solve of its own and shares no vertex with its neighbours', so a
// piece a seam cuts was two pieces to min_piece_faces, and both halves went
// when each was under it. reconstruct_tiled links the tiles' edge vertices
// that meet across a seam (SurfaceResult::seam_links), and mesh_pieces
// counts a piece through them.
#include <QtTest/QtTest>

#include "core/pipeline/mesh_components.h"
#include "core/pipeline/reconstruct.h"
#include "tests/support/test_support.h"

using namespace wildocc;

namespace {
// A strip of `quads` unit-width quads (2 faces each) from x = x0, y ∈ [0, 1].
void add_strip(TriangleMesh& m, float x0, int quads) {
  const auto first = static_cast<uint32_t>(m.vertices.size());
  for (int c = 0; c <= quads; ++c) {
    m.vertices.push_back({x0 + 0.1f * static_cast<float>(c), 0.f, 0.f});
    m.vertices.push_back({x0 + 0.1f * static_cast<float>(c), 1.f, 0.f});
  }
  for (uint32_t c = 0; c < static_cast<uint32_t>(quads); ++c) {
    const uint32_t v = first + 2 * c;
    m.faces.push_back({v, v + 2, v + 1});
    m.faces.push_back({v + 1, v + 2, v + 3});
  }
}

// The plate z = 0, x ∈ [x0, x1], y ∈ [0, 3], sampled 4 cm apart, seen from
// 2 m above its middle.
void add_plate(std::vector<Eigen::Vector3f>& points, std::vector<Eigen::Vector3f>& origins, float x0, float x1) {
  for (float x = x0; x <= x1; x += 0.04f)
    for (float y = 0; y <= 3.0f; y += 0.04f) {
      points.emplace_back(x, y, 0.f);
      origins.emplace_back(0.5f * (x0 + x1), 1.5f, 2.f);
    }
}

PoissonSettings tiled_settings() {
  PoissonSettings s{8, 30, "distance", 0.15, 0.1, 0};
  s.finest_cell = 0.1;
  s.tile = 4;  // the plates' 8 m cut at x = 4
  s.tile_margin = 2;
  return s;
}

// Faces whose centroid lies left (x < 4) and right of the seam, per piece.
std::vector<std::array<size_t, 2>> sides_of_pieces(const TriangleMesh& m, const MeshPieces& pieces) {
  std::vector<std::array<size_t, 2>> sides(pieces.piece_faces.size(), {0, 0});
  for (size_t f = 0; f < m.faces.size(); ++f) {
    float x = 0;
    for (uint32_t v : m.faces[f]) x += m.vertices[v][0] / 3;
    ++sides[pieces.piece_of_face[f]][x < 4 ? 0 : 1];
  }
  return sides;
}
}  // namespace

class TestTileSeams : public QObject {
  Q_OBJECT

 private slots:
  // Two strips of 30 faces 1 cm apart: two pieces of 30, both dropped at 50
  // faces; one of 60 through a link across the gap, kept.
  void linked_vertices_join_their_pieces() {
    TriangleMesh m;
    add_strip(m, 0.f, 15);
    add_strip(m, 1.51f, 15);
    QCOMPARE(mesh_pieces(m).piece_faces, (std::vector<size_t>{30, 30}));
    QVERIFY(without_small_pieces(m, 50).faces.empty());
    const VertexLinks links{{30, 32}};  // the first strip's last corner at y = 0, the second's first
    QCOMPARE(mesh_pieces(m, links).piece_faces, std::vector<size_t>{60});
    size_t removed = 0;
    QCOMPARE(without_small_pieces(m, 50, &removed, nullptr, links).faces.size(), size_t(60));
    QCOMPARE(removed, size_t(0));
  }

  // A plate across the seam of two tiles is one piece through the seam
  // links, kept at a min_piece_faces above either tile's half of it; without
  // the links each half is a piece of its own and both are dropped.
  void a_piece_a_seam_cuts_is_one_piece() {
    std::vector<Eigen::Vector3f> points, origins;
    add_plate(points, origins, 0.f, 8.f);
    const SurfaceResult r = reconstruct_tiled(points, origins, tiled_settings(), "plate");
    QCOMPARE(r.tiles, size_t(2));
    const MeshPieces apart = mesh_pieces(r.mesh), joined = mesh_pieces(r.mesh, r.seam_links);
    const auto sides = sides_of_pieces(r.mesh, apart);
    qInfo("%zu faces; %zu seam links; largest piece %zu faces apart (%zu | %zu), %zu joined", r.mesh.faces.size(),
          r.seam_links.size(), apart.piece_faces[0], sides[0][0], sides[0][1], joined.piece_faces[0]);
    QVERIFY(sides[0][0] == 0 || sides[0][1] == 0);  // the tiles share no edge
    QVERIFY(joined.piece_faces[0] >= apart.piece_faces[0] + apart.piece_faces[1]);
    const auto joined_sides = sides_of_pieces(r.mesh, joined);
    QVERIFY(joined_sides[0][0] > 1000 && joined_sides[0][1] > 1000);  // both halves
    const size_t above_either_half = apart.piece_faces[0] + 1;
    const size_t kept = without_small_pieces(r.mesh, above_either_half, nullptr, nullptr, r.seam_links).faces.size();
    QVERIFY(kept >= joined.piece_faces[0]);
    QVERIFY(without_small_pieces(r.mesh, above_either_half).faces.size() < kept - 1000);
  }

  // Two plates 1 m apart across the seam stay two pieces: a link joins
  // only edges that meet.
  void pieces_apart_across_a_seam_stay_apart() {
    std::vector<Eigen::Vector3f> points, origins;
    add_plate(points, origins, 0.f, 3.5f);
    add_plate(points, origins, 4.5f, 8.f);
    const SurfaceResult r = reconstruct_tiled(points, origins, tiled_settings(), "plates");
    QCOMPARE(r.tiles, size_t(2));
    const MeshPieces joined = mesh_pieces(r.mesh, r.seam_links);
    const auto sides = sides_of_pieces(r.mesh, joined);
    for (size_t p = 0; p < sides.size(); ++p) QVERIFY(sides[p][0] == 0 || sides[p][1] == 0);
    QVERIFY(joined.piece_faces.size() >= 2 && joined.piece_faces[1] > 1000);
  }
};

QTEST_GUILESS_MAIN(TestTileSeams)
#include "test_tile_seams.moc"
