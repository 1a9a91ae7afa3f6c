// Faces on voxel boundaries (issue 35, item 6). Voxel (i, j, k) covers
// [min + i·s, min + (i+1)·s) on each axis (SPEC §2): a boundary belongs to
// the voxel above it, so a face lying in a boundary plane, or touching a
// voxel only on its upper face, edge or corner, marks the voxel above, as a
// point there does (GridSpec::voxel_of), and not the one below.
#include <QtTest/QtTest>

#include <cmath>
#include <random>
#include <set>

#include "core/pipeline/voxelize.h"
#include "tests/support/test_support.h"

using namespace wildocc;

namespace {
// A grid whose boundaries and quarter-voxel points are exact in float and
// double (s = 0.25 m, min on a multiple of it): ties are exact ties.
GridSpec exact_grid() { return GridSpec::from_range({-2, -2, -1, 2, 2, 1}, 0.25); }  // 16 × 16 × 8

// The point `q` in voxel units of `g` (q = (p − min) / s), in metres.
Eigen::Vector3d metres(const GridSpec& g, const Eigen::Vector3d& q) { return g.min + g.voxel_size * q; }

std::array<float, 3> as_vertex(const Eigen::Vector3d& p) {
  return {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())};
}

void add_face(TriangleMesh& m, const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const auto first = static_cast<uint32_t>(m.vertices.size());
  for (const auto* p : {&a, &b, &c}) m.vertices.push_back(as_vertex(*p));
  m.faces.push_back({first, first + 1, first + 2});
}

std::set<VoxelIndex> marked(const TriangleMesh& m, const GridSpec& g) {
  std::vector<uint8_t> occupied;
  voxelize_mesh(MeshIndex(m), Eigen::Isometry3d::Identity(), g, VoxelizeMode::Faces, occupied);
  std::set<VoxelIndex> voxels;
  for (size_t v = 0; v < occupied.size(); ++v)
    if (occupied[v]) voxels.insert(g.unravel(v));
  return voxels;
}

// One face given in voxel units of `g`.
std::set<VoxelIndex> marked_by(const GridSpec& g, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                               const Eigen::Vector3d& c) {
  TriangleMesh m;
  add_face(m, metres(g, a), metres(g, b), metres(g, c));
  return marked(m, g);
}

// The axis `axis` first, the other two after it in cyclic order.
Eigen::Vector3d on_axes(int axis, double along, double u, double w) {
  Eigen::Vector3d p;
  p[axis] = along;
  p[(axis + 1) % 3] = u;
  p[(axis + 2) % 3] = w;
  return p;
}

VoxelIndex index_on_axes(int axis, int along, int u, int w) {
  const Eigen::Vector3d p = on_axes(axis, along, u, w);
  return {static_cast<int>(p[0]), static_cast<int>(p[1]), static_cast<int>(p[2])};
}
}  // namespace

class TestVoxelBoundaries : public QObject {
  Q_OBJECT

 private slots:
  // On the paper's 0.2 m voxels a plane min + n·s is not exact in float:
  // a face lying in it marks the one layer GridSpec::voxel_of puts its
  // points in (the layer above the plane n, unless rounding puts it below
  // by an ulp), never both layers and never none. Every plane of each axis,
  // the grid's lowest included; the face spans 6 voxels across.
  void a_face_in_a_boundary_plane_marks_the_layer_voxel_of_names() {
    const GridSpec g = GridSpec::from_range({-2, -2, -1, 2, 2, 1}, 0.2);  // 20 × 20 × 10
    for (int axis = 0; axis < 3; ++axis)
      for (int plane = 0; plane < g.dims[static_cast<size_t>(axis)]; ++plane) {
        const double along = g.min[axis] + plane * g.voxel_size;
        const auto at = [&](double u, double w) {
          Eigen::Vector3d p = metres(g, on_axes(axis, 0, u, w));
          p[axis] = along;
          return p;
        };
        TriangleMesh m;
        add_face(m, at(2.3, 2.3), at(7.7, 2.3), at(2.3, 2.8));
        const Eigen::Vector3d vertex(m.vertices[0][0], m.vertices[0][1], m.vertices[0][2]);
        const auto layer = g.voxel_of(vertex);
        QVERIFY(layer.has_value());
        const int expected_layer = (*layer)[static_cast<size_t>(axis)];
        QVERIFY(expected_layer == plane || expected_layer == plane - 1);
        std::set<VoxelIndex> expected;
        for (int u = 2; u <= 7; ++u) expected.insert(index_on_axes(axis, expected_layer, u, 2));
        const std::set<VoxelIndex> got = marked(m, g);
        if (got != expected)
          QFAIL(qPrintable(QString("axis %1, plane %2: %3 voxels marked, %4 expected in layer %5")
                               .arg(axis).arg(plane).arg(got.size()).arg(expected.size()).arg(expected_layer)));
      }
  }

  // A vertical face in the plane x + y = i + j + 2 touches voxel (i, j, k)
  // only along its upper edge x = i + 1, y = j + 1: that edge is voxel
  // (i + 1, j + 1, k)'s.
  void a_face_touching_an_upper_edge_marks_the_voxel_beyond_it() {
    const GridSpec g = exact_grid();
    const int i = 5, j = 6, k = 3;
    const std::set<VoxelIndex> got =
        marked_by(g, {i + 0.5, j + 1.5, k + 0.2}, {i + 1.5, j + 0.5, k + 0.2}, {i + 1.0, j + 1.0, k + 0.8});
    QVERIFY(!got.count({i, j, k}));
    for (const VoxelIndex& v : {VoxelIndex{i + 1, j, k}, VoxelIndex{i, j + 1, k}, VoxelIndex{i + 1, j + 1, k}})
      QVERIFY(got.count(v));
    QCOMPARE(got.size(), size_t(3));
  }

  // The face in the plane x + y + z = i + j + k + 3 touches voxel (i, j, k)
  // only at its upper corner, the lower corner of (i + 1, j + 1, k + 1).
  void a_face_touching_an_upper_corner_marks_the_voxel_beyond_it() {
    const GridSpec g = exact_grid();
    const int i = 4, j = 4, k = 2;
    const std::set<VoxelIndex> got =
        marked_by(g, {i + 3.0, j + 0.0, k + 0.0}, {i + 0.0, j + 3.0, k + 0.0}, {i + 0.0, j + 0.0, k + 3.0});
    QVERIFY(!got.count({i, j, k}));
    QVERIFY(got.count({i + 1, j + 1, k + 1}));
  }

  // A face in a plane marks the layer above it, a face in the grid's top
  // plane nothing (that plane is outside the grid, as voxel_of says), one in
  // its lowest plane the lowest layer.
  void a_face_in_a_plane_of_exact_voxels_marks_the_layer_above() {
    const GridSpec g = exact_grid();
    std::set<VoxelIndex> layer_3;
    for (int j = 2; j <= 5; ++j) layer_3.insert({3, j, 1});
    QCOMPARE(marked_by(g, {3, 2.5, 1.2}, {3, 5.5, 1.2}, {3, 2.5, 1.6}), layer_3);
    QVERIFY(marked_by(g, {16, 2.5, 1.2}, {16, 5.5, 1.2}, {16, 2.5, 1.6}).empty());
    std::set<VoxelIndex> bottom;
    for (int j = 2; j <= 5; ++j) bottom.insert({j, 4, 0});
    QCOMPARE(marked_by(g, {2.5, 4.2, 0}, {5.5, 4.2, 0}, {2.5, 4.6, 0}), bottom);
  }

  // Faces with corners on the quarter-voxel lattice (every kind of touch:
  // faces in planes, on edges, at corners, across the grid's sides), each
  // alone, mark the voxels they truly share a point with: those they overlap
  // once each box's upper sides are pulled in by 2^-20 voxel (no lattice face
  // reaches into a half-open voxel by less; a power of two keeps every bound exact), among them every voxel holding
  // one of their corners.
  void lattice_faces_mark_the_half_open_voxels_they_share_a_point_with() {
    const GridSpec g = exact_grid();
    std::mt19937 rng(35);
    std::uniform_int_distribution<int> base_x(-4, 4 * 16 + 4), base_y(-4, 4 * 16 + 4), base_z(-4, 4 * 8 + 4);
    std::uniform_int_distribution<int> step(-8, 8);
    const double pull = std::ldexp(1.0, -20);
    const Eigen::Vector3d half = Eigen::Vector3d::Constant(0.5 - pull / 2);
    size_t ties = 0, wrong = 0;
    for (int f = 0; f < 3000; ++f) {
      const Eigen::Vector3d base(base_x(rng), base_y(rng), base_z(rng));
      std::array<Eigen::Vector3d, 3> q;
      for (auto& corner : q) corner = 0.25 * (base + Eigen::Vector3d(step(rng), step(rng), step(rng)));
      std::set<VoxelIndex> expected;
      for (int i = 0; i < g.dims[0]; ++i)
        for (int j = 0; j < g.dims[1]; ++j)
          for (int k = 0; k < g.dims[2]; ++k) {
            // [i, i+1 − pull] and [i, i+1 + pull] on each axis.
            const Eigen::Vector3d centre = Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5) - Eigen::Vector3d::Constant(pull / 2);
            const Eigen::Vector3d grown = centre + Eigen::Vector3d::Constant(pull);
            if (triangle_overlaps_box(centre, half, q[0], q[1], q[2])) expected.insert({i, j, k});
            else if (triangle_overlaps_box(grown, Eigen::Vector3d::Constant(0.5 + pull / 2), q[0], q[1], q[2]))
              ++ties;
          }
      for (const auto& corner : q)
        if (const auto v = g.voxel_of(metres(g, corner))) QVERIFY(expected.count(*v));
      wrong += marked_by(g, q[0], q[1], q[2]) != expected;
    }
    qInfo("%zu (face, voxel) pairs touch only on upper sides; %zu of 3000 faces mark other voxels", ties, wrong);
    QVERIFY(ties > 100);  // the lattice makes many such ties
    QCOMPARE(wrong, size_t(0));
  }
};

QTEST_GUILESS_MAIN(TestVoxelBoundaries)
#include "test_voxel_boundaries.moc"
