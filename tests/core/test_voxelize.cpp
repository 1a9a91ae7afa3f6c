// Stage 5, the mesh and the points into a scan's grid: exact triangle-box
// rasterization, the vertex binning kept for parity, the points that occupy
// their voxels.
#include <QtTest/QtTest>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

#include "core/ontology/ontology.h"
#include "core/pipeline/gt_config.h"
#include "core/pipeline/voxelize.h"
#include "core/common/error.h"
#include "tests/support/test_support.h"

using namespace wildocc;

namespace {
GridSpec small_grid() { return GridSpec::from_range({-2, -2, -1, 2, 2, 1}, 0.2); }

std::set<size_t> marked_voxels(const std::vector<uint8_t>& occupied) {
  std::set<size_t> marked;
  for (size_t v = 0; v < occupied.size(); ++v)
    if (occupied[v]) marked.insert(v);
  return marked;
}
}  // namespace

class TestVoxelize : public QObject {
  Q_OBJECT

 private slots:
  // occupy_points: the voxels holding a window point, found through 4 m
  // tiles, in a grid placed anywhere in the world; points outside it ignored.
  void points_occupy_the_voxels_they_lie_in() {
    const GridSpec g = GridSpec::from_range({-10, -10, -3, 10, 10, 3}, 0.2);
    const Eigen::Isometry3d world_from_ego = Eigen::Translation3d(100, 50, 1) * Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ());
    std::vector<Eigen::Vector3f> world;
    std::set<size_t> expected;
    for (int n = 0; n < 5000; ++n) {
      // A spiral out past the grid's corners (|x|, |y| up to 14 m).
      const Eigen::Vector3d ego(0.0028 * n * std::cos(0.01 * n), 0.0028 * n * std::sin(0.01 * n), -2.5 + 0.001 * n);
      world.push_back((world_from_ego * ego).cast<float>());
      if (auto v = g.voxel_of((world_from_ego.inverse() * world.back().cast<double>()))) expected.insert(g.linear_index((*v)[0], (*v)[1], (*v)[2]));
    }
    const PointTileIndex index(world);
    std::vector<uint8_t> occupied(g.voxel_count(), 0);
    index.mark_voxels(world_from_ego.inverse(), g, occupied);
    std::set<size_t> marked;
    for (size_t v = 0; v < occupied.size(); ++v)
      if (occupied[v]) marked.insert(v);
    QVERIFY(expected.size() > 1000 && expected.size() < world.size());  // some points lie outside the grid
    qInfo("%zu voxels expected, %zu marked", expected.size(), marked.size());
    QCOMPARE(marked, expected);
    GtConfig c;
    const std::string before = c.hash(Ontology::default_ontology());
    c.occupy_points = "non_ground";
    QVERIFY(c.hash(Ontology::default_ontology()) != before);
    c.occupy_points = "ground";
    QVERIFY_EXCEPTION_THROWN(c.check(), Error);
  }

  void triangle_box_overlap_is_exact() {
    const Eigen::Vector3d c(0, 0, 0), h(0.1, 0.1, 0.1);
    QVERIFY(triangle_overlaps_box(c, h, {-1, -1, 0.05}, {1, -1, 0.05}, {0, 1, 0.05}));    // through the box
    QVERIFY(!triangle_overlaps_box(c, h, {-1, -1, 0.15}, {1, -1, 0.15}, {0, 1, 0.15}));   // above it
    QVERIFY(!triangle_overlaps_box(c, h, {0.3, 0.3, -1}, {0.3, 0.3, 1}, {1, 1, 0}));      // beside it
    // The plane passes the box's corner region but the triangle's edge stops short.
    QVERIFY(!triangle_overlaps_box(c, h, {0.12, -1, 0}, {1, -1, 0}, {0.12 + 0.9, 1, 0}));
    QVERIFY(triangle_overlaps_box(c, h, {0.09, 0.09, 0.09}, {2, 0, 0}, {0, 2, 0}));      // a corner inside
  }

  void faces_leave_no_holes_where_vertices_do() {
    TriangleMesh m;
    m.vertices = {{-1.9f, -1.9f, 0.05f}, {1.9f, -1.9f, 0.05f}, {-1.9f, 1.9f, 0.05f}};
    m.faces = {{0, 1, 2}};
    const MeshIndex index(m);
    const GridSpec g = small_grid();
    std::vector<uint8_t> faces, vertices;
    voxelize_mesh(index, Eigen::Isometry3d::Identity(), g, VoxelizeMode::Faces, faces);
    voxelize_mesh(index, Eigen::Isometry3d::Identity(), g, VoxelizeMode::Vertices, vertices);
    const auto count = [](const std::vector<uint8_t>& v) { return std::count(v.begin(), v.end(), 1); };
    QCOMPARE(count(vertices), 3L);
    QVERIFY(count(faces) >= 190);  // half of the 20×20 layer at z ∈ [0, 0.2)
    for (int i = 0; i < 20; ++i)
      for (int j = 0; j < 20; ++j) {
        // The hypotenuse is x + y = 0: voxels wholly below it are covered, wholly above it are not.
        if (i + j <= 18) QCOMPARE(int(faces[g.linear_index(i, j, 5)]), 1);
        if (i + j >= 21) QCOMPARE(int(faces[g.linear_index(i, j, 5)]), 0);
      }
    QCOMPARE(int(faces[g.linear_index(0, 0, 4)]), 0);  // the layer below stays empty
  }

  // Triangles of every size around a tilted grid, many straddling its faces
  // and corners: what voxelize_mesh marks (the faces near the grid's
  // footprint, each tested on the voxels of its bounding box, a face inside
  // one voxel marking it at once) must be what testing every face against
  // every voxel marks.
  void voxelize_marks_what_testing_every_face_on_every_voxel_marks() {
    const GridSpec g = small_grid();  // 20 x 20 x 10 voxels
    const Eigen::Isometry3d world_from_ego = Eigen::Translation3d(37.5, -12.25, 3) *
                                             Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitZ()) *
                                             Eigen::AngleAxisd(0.12, Eigen::Vector3d::UnitY()) *
                                             Eigen::AngleAxisd(-0.07, Eigen::Vector3d::UnitX());
    const Eigen::Isometry3d ego_from_world = world_from_ego.inverse();
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    std::uniform_real_distribution<double> size_exponent(std::log(0.02), std::log(2.5));
    TriangleMesh mesh;
    for (uint32_t f = 0; f < 4000; ++f) {
      // Centroids in the grid's box grown by 1.5 m; edges from 2 cm to 2.5 m.
      const Eigen::Vector3d centre(3.5 * unit(rng), 3.5 * unit(rng), 2.5 * unit(rng));
      const double size = std::exp(size_exponent(rng));
      for (int corner = 0; corner < 3; ++corner) {
        const Eigen::Vector3d ego = centre + size * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
        const Eigen::Vector3f world = (world_from_ego * ego).cast<float>();
        mesh.vertices.push_back({world.x(), world.y(), world.z()});
      }
      mesh.faces.push_back({3 * f, 3 * f + 1, 3 * f + 2});
    }
    std::vector<uint8_t> every_face(g.voxel_count(), 0);
    size_t touching = 0;
    const Eigen::Vector3d half = Eigen::Vector3d::Constant(0.5 * g.voxel_size);
    for (const auto& face : mesh.faces) {
      Eigen::Vector3d v[3];
      for (int c = 0; c < 3; ++c) {
        const auto& p = mesh.vertices[face[static_cast<size_t>(c)]];
        v[c] = ego_from_world * Eigen::Vector3d(p[0], p[1], p[2]);
      }
      bool touches = false;
      for (int i = 0; i < g.dims[0]; ++i)
        for (int j = 0; j < g.dims[1]; ++j)
          for (int k = 0; k < g.dims[2]; ++k)
            if (triangle_overlaps_box(g.center(i, j, k), half, v[0], v[1], v[2])) every_face[g.linear_index(i, j, k)] = 1, touches = true;
      touching += touches;
    }
    const MeshIndex index(mesh);
    qInfo("%zu faces, %zu touch the grid", mesh.faces.size(), touching);
    QVERIFY(touching > 100 && touching < mesh.faces.size());  // some lie wholly outside
    std::vector<uint8_t> voxelized;
    voxelize_mesh(index, ego_from_world, g, VoxelizeMode::Faces, voxelized);
    QVERIFY(marked_voxels(every_face).size() > 1000);
    QCOMPARE(marked_voxels(voxelized), marked_voxels(every_face));
  }
};

QTEST_GUILESS_MAIN(TestVoxelize)
#include "test_voxelize.moc"
