// The pieces of a mesh (CGAL, core/pipeline/mesh_components.h) and
// generate's min_piece_faces, which drops the small ones after trimming.
#include <QtTest/QtTest>

#include "core/common/error.h"
#include "core/common/progress.h"
#include "core/formats/occupancy_io.h"
#include "core/ontology/ontology.h"
#include "core/pipeline/generate.h"
#include "core/pipeline/gt_config.h"
#include "core/pipeline/mesh_components.h"
#include "core/rellis/layout.h"
#include "core/rellis/sequence.h"
#include "tests/support/test_support.h"

using namespace wildocc;
namespace fs = std::filesystem;

namespace {

// A unit square of two triangles at height z, x from x0.
void add_square(TriangleMesh& mesh, float x0, float z) {
  const auto v = static_cast<uint32_t>(mesh.vertices.size());
  mesh.vertices.push_back({x0, 0, z});
  mesh.vertices.push_back({x0 + 1, 0, z});
  mesh.vertices.push_back({x0 + 1, 1, z});
  mesh.vertices.push_back({x0, 1, z});
  mesh.faces.push_back({v, v + 1, v + 2});
  mesh.faces.push_back({v, v + 2, v + 3});
}

void add_triangle(TriangleMesh& mesh, std::array<float, 3> a, std::array<float, 3> b, std::array<float, 3> c) {
  const auto v = static_cast<uint32_t>(mesh.vertices.size());
  mesh.vertices.insert(mesh.vertices.end(), {a, b, c});
  mesh.faces.push_back({v, v + 1, v + 2});
}

// A strip of `n` squares along x sharing their edges (2n faces, one piece).
void add_strip(TriangleMesh& mesh, int n, float z) {
  const auto first = static_cast<uint32_t>(mesh.vertices.size());
  for (int i = 0; i <= n; ++i) {
    mesh.vertices.push_back({static_cast<float>(i), 0, z});
    mesh.vertices.push_back({static_cast<float>(i), 1, z});
  }
  for (uint32_t i = 0; i < static_cast<uint32_t>(n); ++i) {
    const uint32_t a = first + 2 * i;
    mesh.faces.push_back({a, a + 2, a + 3});
    mesh.faces.push_back({a, a + 3, a + 1});
  }
}

std::set<std::array<float, 9>> face_coordinates(const TriangleMesh& mesh) {
  std::set<std::array<float, 9>> faces;
  for (const auto& f : mesh.faces) {
    std::array<float, 9> c{};
    for (int k = 0; k < 3; ++k)
      for (int d = 0; d < 3; ++d) c[static_cast<size_t>(3 * k + d)] = mesh.vertices[f[static_cast<size_t>(k)]][static_cast<size_t>(d)];
    faces.insert(c);
  }
  return faces;
}

}  // namespace

class TestMeshPieces : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;
  SilentProgress quiet_;
  fs::path path(const std::string& name) { return fs::path(tmp_.path().toStdString()) / name; }

 private slots:
  // Faces joined through an edge are one piece, whatever their orientation;
  // faces that touch at a vertex only are not.
  void pieces_join_faces_through_edges_only() {
    TriangleMesh mesh;
    add_strip(mesh, 3, 0);                       // faces 0-5: 6 faces
    add_triangle(mesh, {10, 0, 0}, {11, 0, 0}, {10, 1, 0});  // face 6, alone
    add_square(mesh, 20, 0);                     // faces 7-8
    std::swap(mesh.faces[8][1], mesh.faces[8][2]);  // one of them turned over
    // Two triangles sharing vertex 0 of a fan only (a bowtie): two pieces.
    const auto apex = static_cast<uint32_t>(mesh.vertices.size());
    mesh.vertices.push_back({30, 0, 0});
    mesh.vertices.push_back({31, 0, 0});
    mesh.vertices.push_back({31, 1, 0});
    mesh.vertices.push_back({29, 0, 0});
    mesh.vertices.push_back({29, -1, 0});
    mesh.faces.push_back({apex, apex + 1, apex + 2});  // face 9
    mesh.faces.push_back({apex, apex + 3, apex + 4});  // face 10

    const MeshPieces pieces = mesh_pieces(mesh);
    QCOMPARE(pieces.piece_faces, (std::vector<size_t>{6, 2, 1, 1, 1}));
    QCOMPARE(pieces.piece_of_face.size(), mesh.faces.size());
    for (size_t f = 0; f < 6; ++f) QCOMPARE(pieces.piece_of_face[f], 0u);
    QCOMPARE(pieces.piece_of_face[7], 1u);
    QCOMPARE(pieces.piece_of_face[8], 1u);
    // The singles in the order of their faces (ties keep face order).
    QCOMPARE(pieces.piece_of_face[6], 2u);
    QCOMPARE(pieces.piece_of_face[9], 3u);
    QCOMPARE(pieces.piece_of_face[10], 4u);
    // CGAL's connected_components (the soup oriented first) finds the same.
    const MeshPieces by_cgal = mesh_pieces_by_cgal(mesh);
    QCOMPARE(by_cgal.piece_faces, pieces.piece_faces);
    QCOMPARE(by_cgal.piece_of_face, pieces.piece_of_face);
  }

  // Three faces on one edge (a fin, as marching cubes leaves where two sheets
  // meet) are one piece: no face of a real surface goes for its topology.
  void faces_on_one_edge_are_one_piece() {
    TriangleMesh mesh;
    mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {0.5f, 1, 0}, {0.5f, -1, 0}, {0.5f, 0, 1}};
    mesh.faces = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
    QCOMPARE(mesh_pieces(mesh).piece_faces, (std::vector<size_t>{3}));
  }

  void small_pieces_are_dropped_and_the_rest_kept_as_it_was() {
    TriangleMesh mesh;
    add_triangle(mesh, {-5, 0, 0}, {-4, 0, 0}, {-5, 1, 0});
    add_strip(mesh, 4, 1);  // 8 faces
    add_square(mesh, 10, 2);
    mesh.vertices.push_back({99, 99, 99});  // used by no face
    TriangleMesh kept_only;
    add_strip(kept_only, 4, 1);

    size_t pieces = 0, faces = 0;
    const TriangleMesh out = without_small_pieces(mesh, 3, &pieces, &faces);
    QCOMPARE(pieces, size_t{2});
    QCOMPARE(faces, size_t{3});
    QCOMPARE(out.faces.size(), size_t{8});
    QCOMPARE(out.vertices.size(), size_t{10});  // the strip's; unused and dropped pieces' vertices gone
    QVERIFY(face_coordinates(out) == face_coordinates(kept_only));
    // Off (0 or 1): the mesh as it was.
    QCOMPARE(without_small_pieces(mesh, 0).faces.size(), mesh.faces.size());
    QCOMPARE(without_small_pieces(mesh, 1).vertices.size(), mesh.vertices.size());
    // A face naming a vertex the mesh does not have is an error, not a read past the end.
    TriangleMesh broken = mesh;
    broken.faces.push_back({0, 1, 500});
    QVERIFY_EXCEPTION_THROWN(mesh_pieces(broken), Error);
  }

  void two_faces_crossing_are_a_self_intersection() {
    TriangleMesh mesh;
    add_triangle(mesh, {0, 0, 0}, {2, 0, 0}, {0, 2, 0});
    add_triangle(mesh, {0.5f, 0.5f, -1}, {0.5f, 0.5f, 1}, {1.5f, -0.5f, 0});
    QCOMPARE(self_intersecting_pairs(mesh), size_t{1});
    TriangleMesh apart;
    add_strip(apart, 3, 0);
    QCOMPARE(self_intersecting_pairs(apart), size_t{0});
  }

  // In the pipeline: dropping pieces only empties voxels (a mesh of fewer
  // faces), never adds one or changes a label; the manifest says how many went.
  void generate_drops_small_pieces_and_only_empties_voxels() {
    const fs::path seq_root = test::synthesize_plot(path("world"), 4);
    const Sequence seq = Sequence::open(seq_root);
    GtConfig c = GtConfig::paper_depths();
    c.depth_ground = 6;
    c.depth_non_ground = 7;
    c.occupy_points = "none";  // the mesh alone, so its pieces show in the grid
    c.min_piece_faces = 0;     // every piece kept (the default drops those under 50 faces)
    generate_ground_truth(seq, path("all_pieces"), c, quiet_);
    GtConfig dropping = c;
    dropping.min_piece_faces = 1000000;  // every piece goes: nothing left of the mesh
    QVERIFY(dropping.hash(Ontology::default_ontology()) != c.hash(Ontology::default_ontology()));
    const GenerateReport r = generate_ground_truth(seq, path("no_pieces"), dropping, quiet_);
    QVERIFY(r.windows.at(0).pieces_dropped.at("ground") > 0);
    QCOMPARE(r.windows.at(0).faces, size_t{0});
    GtConfig some = c;
    some.min_piece_faces = 20;
    const GenerateReport rs = generate_ground_truth(seq, path("big_pieces"), some, quiet_);

    size_t all_occupied = 0, big_occupied = 0;
    for (uint32_t frame = 0; frame < seq.size(); ++frame) {
      const std::string name = layout::frame_name(frame) + ".npy";
      const OccupancyGrid all = read_occupancy(path("all_pieces") / name, OccupancyFormat::WildOcc, c.grid, Ontology::default_ontology());
      const OccupancyGrid big = read_occupancy(path("big_pieces") / name, OccupancyFormat::WildOcc, c.grid, Ontology::default_ontology());
      const OccupancyGrid none = read_occupancy(path("no_pieces") / name, OccupancyFormat::WildOcc, c.grid, Ontology::default_ontology());
      QCOMPARE(none.occupied_count(), size_t{0});
      for (size_t i = 0; i < all.size(); ++i)
        if (big.labels()[i] != kEmpty) QCOMPARE(big.labels()[i], all.labels()[i]);
      all_occupied += all.occupied_count();
      big_occupied += big.occupied_count();
    }
    QVERIFY(big_occupied > all_occupied / 2);
    const size_t dropped = rs.windows.at(0).pieces_dropped.at("ground") + rs.windows.at(0).pieces_dropped.at("non_ground");
    QVERIFY2(dropped > 0, "the 4-scan plot's meshes have small pieces");
    QVERIFY(big_occupied < all_occupied);
    const std::string manifest = test::read_bytes(path("big_pieces") / "manifest.json");
    QVERIFY(manifest.find("\"pieces_dropped\"") != std::string::npos);
    QVERIFY(manifest.find("\"min_piece_faces\": 20") != std::string::npos);

    GtConfig bad = c;
    bad.min_piece_faces = -1;
    QVERIFY_EXCEPTION_THROWN(bad.check(), Error);
  }
};

QTEST_GUILESS_MAIN(TestMeshPieces)
#include "test_mesh_pieces.moc"
