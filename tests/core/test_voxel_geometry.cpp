// Exposed faces and ray picking on a grid, and camera projection: the view
// and pick logic, testable without a GPU.
#include <QtTest/QtTest>

#include <algorithm>
#include <random>
#include <tuple>

#include "core/grid/grid_lod.h"
#include "core/grid/voxel_geometry.h"
#include "core/rellis/projection.h"
#include "tests/support/test_support.h"

using namespace wildocc;

namespace {
GridSpec grid() { return GridSpec::from_range({0, -1, -1, 2, 1, 1}, 0.2); }  // 10×10×10

// A face as a comparable value: voxel, label, corners.
using Face = std::tuple<uint32_t, uint8_t, std::array<float, 12>>;
std::vector<Face> face_set(const std::vector<const VoxelFaces*>& parts) {
  std::vector<Face> out;
  for (const VoxelFaces* faces : parts)
    for (size_t f = 0; f < faces->face_count(); ++f) {
      std::array<float, 12> corners;
      for (size_t c = 0; c < 4; ++c)
        for (int a = 0; a < 3; ++a) corners[3 * c + a] = faces->corners[4 * f + c][a];
      out.emplace_back(faces->voxels[f], faces->labels[f], corners);
    }
  std::sort(out.begin(), out.end());
  return out;
}

// A quad cut back into the voxel faces it covers: (voxel, outward direction
// as axis·2 + positive, label). The quad's corner winding gives the direction,
// so a flipped quad shows as a wrong direction.
using UnitFace = std::tuple<uint32_t, int, uint8_t>;
std::vector<UnitFace> unit_faces(const std::vector<const VoxelFaces*>& parts, const GridSpec& g) {
  std::vector<UnitFace> out;
  for (const VoxelFaces* faces : parts)
    for (size_t f = 0; f < faces->face_count(); ++f) {
      const Eigen::Vector3f* c = &faces->corners[4 * f];
      const Eigen::Vector3f normal = (c[1] - c[0]).cross(c[2] - c[0]);
      int axis = 0;
      for (int a = 1; a < 3; ++a)
        if (std::abs(normal[a]) > std::abs(normal[axis])) axis = a;
      Eigen::Vector3f lo = c[0], hi = c[0];
      for (int n = 1; n < 4; ++n) lo = lo.cwiseMin(c[n]), hi = hi.cwiseMax(c[n]);
      const auto [i0, j0, k0] = g.unravel(faces->voxels[f]);
      VoxelIndex extent;
      for (int a = 0; a < 3; ++a)
        extent[a] = a == axis ? 1 : static_cast<int>(std::lround((hi[a] - lo[a]) / g.voxel_size));
      for (int i = 0; i < extent[0]; ++i)
        for (int j = 0; j < extent[1]; ++j)
          for (int k = 0; k < extent[2]; ++k)
            out.emplace_back(static_cast<uint32_t>(g.linear_index(i0 + i, j0 + j, k0 + k)),
                             2 * axis + (normal[axis] > 0), faces->labels[f]);
    }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<Face> chunk_faces(const ChunkedFaces& chunks) {
  std::vector<const VoxelFaces*> parts;
  for (size_t c = 0; c < chunks.chunk_count(); ++c) parts.push_back(&chunks.chunk(c));
  return face_set(parts);
}

// One round of edits: random voxels, voxels on a chunk border (either side),
// and a brush-like ball; labels include empty and ignore.
void random_edits(OccupancyGrid& occ, int chunk, std::mt19937& rng) {
  const VoxelIndex d = occ.dims();
  auto label = [&] {
    const int r = static_cast<int>(rng() % 11);
    return static_cast<uint8_t>(r == 9 ? 255 : r == 10 ? 0 : r);
  };
  auto coord = [&](int a) {
    return static_cast<int>(rng() % static_cast<unsigned>(d[static_cast<size_t>(a)]));
  };
  for (int n = 0; n < 3; ++n) occ.set(coord(0), coord(1), coord(2), label());
  for (int n = 0; n < 4; ++n) {
    VoxelIndex v{coord(0), coord(1), coord(2)};
    const int a = static_cast<int>(rng() % 3);
    const int border = chunk * static_cast<int>(1 + rng() % static_cast<unsigned>(std::max(
                                                                1, (d[static_cast<size_t>(a)] - 1) / chunk)));
    v[static_cast<size_t>(a)] = std::min(d[static_cast<size_t>(a)] - 1, border - static_cast<int>(rng() % 2));
    occ.set(v[0], v[1], v[2], label());
  }
  const VoxelIndex c{coord(0), coord(1), coord(2)};
  const uint8_t paint = label();
  for (int i = c[0] - 2; i <= c[0] + 2; ++i)
    for (int j = c[1] - 2; j <= c[1] + 2; ++j)
      for (int k = c[2] - 2; k <= c[2] + 2; ++k)
        if (occ.contains(i, j, k) &&
            (i - c[0]) * (i - c[0]) + (j - c[1]) * (j - c[1]) + (k - c[2]) * (k - c[2]) <= 4)
          occ.set(i, j, k, paint);
}
}  // namespace

class TestVoxelGeometry : public QObject {
  Q_OBJECT
 private slots:
  void a_lone_voxel_has_six_faces_and_neighbours_share_none() {
    const GridSpec g = grid();
    OccupancyGrid occ(g.dims);
    occ.set(3, 3, 3, 1);
    QCOMPARE(exposed_faces(occ, g, {}).face_count(), size_t(6));
    occ.set(4, 3, 3, 2);
    const VoxelFaces two = exposed_faces(occ, g, {});
    QCOMPARE(two.face_count(), size_t(10));
    QCOMPARE(two.corners.size(), size_t(40));
    VoxelFilter hide_tree;
    hide_tree.visible[2] = false;
    QCOMPARE(exposed_faces(occ, g, hide_tree).face_count(), size_t(6));  // a hidden neighbour exposes the face
    VoxelFilter slice;
    slice.k_max = 2;
    QCOMPARE(exposed_faces(occ, g, slice).face_count(), size_t(0));
    occ.set(5, 5, 5, 255);  // ignore is never drawn
    QCOMPARE(exposed_faces(occ, g, {}).face_count(), size_t(10));
  }

  void the_clipping_box_hides_voxels_outside_it() {
    const GridSpec g = grid();
    OccupancyGrid occ(g.dims);
    occ.set(2, 2, 2, 1);
    occ.set(7, 7, 7, 1);
    VoxelFilter box;
    box.box_min = {0, 0, 0};
    box.box_max = {4, 4, 4};
    QVERIFY(box.clips());
    QVERIFY(!VoxelFilter{}.clips());
    QCOMPARE(exposed_faces(occ, g, box).face_count(), size_t(6));
    const auto outside = first_voxel_on_ray(occ, g, box, g.center(7, 7, 7) - Eigen::Vector3d(3, 0, 0), {1, 0, 0});
    QVERIFY(!outside);  // the clipped voxel cannot be picked
    const auto inside = first_voxel_on_ray(occ, g, box, g.center(2, 2, 2) - Eigen::Vector3d(3, 0, 0), {1, 0, 0});
    QVERIFY(inside);
    QCOMPARE(inside->voxel, (VoxelIndex{2, 2, 2}));
  }

  void a_coarse_grid_keeps_each_blocks_most_frequent_shown_label() {
    const GridSpec g = grid();
    OccupancyGrid occ(g.dims);
    occ.set(0, 0, 0, 3);
    occ.set(1, 0, 0, 3);
    occ.set(1, 1, 0, 2);  // block (0,0,0): two 3s beat one 2
    occ.set(9, 9, 9, 5);  // block (4,4,4)
    const CoarseGrid coarse = coarsen(occ, g, {}, 2);
    QCOMPARE(coarse.spec.dims, (VoxelIndex{5, 5, 5}));
    QCOMPARE(coarse.spec.voxel_size, 0.4);
    QCOMPARE(coarse.grid.at(0, 0, 0), uint8_t(3));
    QCOMPARE(coarse.grid.at(4, 4, 4), uint8_t(5));
    QCOMPARE(coarse.grid.occupied_count(), size_t(2));
    VoxelFilter no_bush;
    no_bush.visible[3] = false;
    QCOMPARE(coarsen(occ, g, no_bush, 2).grid.at(0, 0, 0), uint8_t(2));  // hidden classes do not vote
  }

  void faces_lie_on_voxel_boundaries() {
    const GridSpec g = grid();
    OccupancyGrid occ(g.dims);
    occ.set(0, 0, 0, 1);
    for (const auto& c : exposed_faces(occ, g, {}).corners) {
      QVERIFY(std::abs(c.x() - 0.0f) < 1e-6f || std::abs(c.x() - 0.2f) < 1e-6f);
      QVERIFY(std::abs(c.y() + 1.0f) < 1e-6f || std::abs(c.y() + 0.8f) < 1e-6f);
    }
  }

  void a_ray_finds_the_first_shown_voxel() {
    const GridSpec g = grid();
    OccupancyGrid occ(g.dims);
    occ.set(6, 5, 5, 3);
    occ.set(8, 5, 5, 2);
    const Eigen::Vector3d origin(-5, 0.1, 0.1), dir(1, 0, 0);
    auto hit = first_voxel_on_ray(occ, g, {}, origin, dir);
    QVERIFY(hit);
    QCOMPARE(hit->voxel, (VoxelIndex{6, 5, 5}));
    QVERIFY(std::abs(hit->distance - (5 + 1.2)) < 1e-9);
    VoxelFilter no_bush;
    no_bush.visible[3] = false;
    hit = first_voxel_on_ray(occ, g, no_bush, origin, dir);
    QCOMPARE(hit->voxel, (VoxelIndex{8, 5, 5}));
    QVERIFY(!first_voxel_on_ray(occ, g, {}, origin, -dir));
    QVERIFY(!first_voxel_on_ray(occ, g, {}, {-5, 5, 0}, dir));  // misses the grid
    // A diagonal ray from above.
    OccupancyGrid floor(g.dims);
    for (int i = 0; i < 10; ++i)
      for (int j = 0; j < 10; ++j) floor.set(i, j, 0, 1);
    hit = first_voxel_on_ray(floor, g, {}, {0.1, -0.9, 1.5}, {1, 1, -2});
    QVERIFY(hit);
    QCOMPARE(hit->voxel[2], 0);
    const Eigen::Vector3d p = Eigen::Vector3d(0.1, -0.9, 1.5) + Eigen::Vector3d(1, 1, -2).normalized() * hit->distance;
    QCOMPARE(*g.voxel_of(p + Eigen::Vector3d(1, 1, -2).normalized() * 1e-6), hit->voxel);
  }

  void a_sub_box_gives_the_whole_grids_faces_of_its_voxels() {
    const GridSpec g = grid();
    OccupancyGrid occ(g.dims);
    std::mt19937 rng(3);
    for (auto& l : occ.labels()) l = rng() % 2 ? static_cast<uint8_t>(1 + rng() % 8) : 0;
    const VoxelFaces whole = exposed_faces(occ, g, {});
    const VoxelFaces left = exposed_faces(occ, g, {}, {0, 0, 0}, {4, 10, 10});
    const VoxelFaces right = exposed_faces(occ, g, {}, {4, 0, 0}, {10, 10, 10});
    QCOMPARE(left.face_count() + right.face_count(), whole.face_count());
    QVERIFY(face_set({&left, &right}) == face_set({&whole}));
  }

  // The view's incremental path: after random edits (many on chunk borders),
  // the chunks hold exactly the faces a full rebuild gives, under filters.
  void chunked_faces_follow_edits_exactly() {
    const GridSpec g = GridSpec::from_range({0, -2.8, -2, 7.4, 3.0, 2.2}, 0.2);  // 37×29×21: partial chunks
    VoxelFilter hidden_class;
    hidden_class.visible[3] = false;
    VoxelFilter slice;
    slice.k_max = 11;
    VoxelFilter box;
    box.box_min = {3, 7, 2};
    box.box_max = {30, 20, 15};
    VoxelFilter all = box;
    all.visible[5] = false;
    all.k_max = 9;
    int filter_index = 0;
    for (const VoxelFilter& filter : {VoxelFilter{}, hidden_class, slice, box, all}) {
      std::mt19937 rng(11 + filter_index++);
      OccupancyGrid occ(g.dims);
      for (auto& l : occ.labels()) l = rng() % 5 < 2 ? static_cast<uint8_t>(1 + rng() % 8) : 0;
      ChunkedFaces chunks(8), merged(8, FaceMerging::Greedy);
      chunks.reset(occ, g, filter);
      merged.reset(occ, g, filter);
      QCOMPARE(chunks.chunk_dims(), (VoxelIndex{5, 4, 3}));
      const VoxelFaces initial = exposed_faces(occ, g, filter);
      QVERIFY(chunk_faces(chunks) == face_set({&initial}));
      for (int round = 0; round < 60; ++round) {
        random_edits(occ, chunks.chunk_size(), rng);
        const ChunkedFaces::Update update = chunks.update(occ);
        const ChunkedFaces::Update merged_update = merged.update(occ);
        QVERIFY(merged_update.rebuilt == update.rebuilt);
        QVERIFY(std::includes(update.rebuilt.begin(), update.rebuilt.end(), update.changed.begin(),
                              update.changed.end()));
        QVERIFY(chunks.grid() == occ);
        const VoxelFaces full = exposed_faces(occ, g, filter);
        QCOMPARE(chunks.face_count(), full.face_count());
        if (chunk_faces(chunks) != face_set({&full}))
          QFAIL(qPrintable(QString("filter %1, round %2: chunk faces differ from a full rebuild")
                               .arg(filter_index - 1)
                               .arg(round)));
        std::vector<const VoxelFaces*> merged_chunks;
        for (size_t c = 0; c < merged.chunk_count(); ++c) merged_chunks.push_back(&merged.chunk(c));
        QCOMPARE(merged.voxel_face_count(), full.face_count());
        if (unit_faces(merged_chunks, g) != unit_faces({&full}, g))
          QFAIL(qPrintable(QString("filter %1, round %2: merged chunks differ from a full rebuild")
                               .arg(filter_index - 1)
                               .arg(round)));
      }
    }
  }

  // Greedy meshing: the merged quads cover the per-voxel faces exactly, once
  // each, facing the same way; a solid block of one label is six quads.
  void merged_quads_cover_exactly_the_exposed_faces() {
    const GridSpec g = GridSpec::from_range({0, -2.8, -2, 7.4, 3.0, 2.2}, 0.2);  // 37×29×21
    OccupancyGrid block(g.dims);
    for (int i = 2; i < 9; ++i)
      for (int j = 3; j < 7; ++j)
        for (int k = 1; k < 6; ++k) block.set(i, j, k, 4);
    const VoxelFaces six = merged_faces(block, g, {}, {0, 0, 0}, g.dims);
    QCOMPARE(six.face_count(), size_t(6));
    QCOMPARE(six.voxel_faces, exposed_faces(block, g, {}).face_count());
    block.set(5, 4, 5, 2);  // another label on the top: the top splits, the sides it touches too
    QVERIFY(merged_faces(block, g, {}, {0, 0, 0}, g.dims).face_count() > 6);

    VoxelFilter hidden_class;
    hidden_class.visible[3] = false;
    VoxelFilter box;
    box.box_min = {3, 7, 2};
    box.box_max = {30, 20, 15};
    box.k_max = 12;
    std::mt19937 rng(21);
    for (const VoxelFilter& filter : {VoxelFilter{}, hidden_class, box}) {
      OccupancyGrid occ(g.dims);
      // Runs of one label along j and k, so merging has work to do.
      for (int i = 0; i < g.dims[0]; ++i)
        for (int j = 0; j < g.dims[1]; ++j)
          for (int k = 0; k < g.dims[2]; ++k)
            occ.set(i, j, k, (i * 7 + j / 5 + k / 4 + static_cast<int>(rng() % 9 == 0)) % 5 < 2 ? 0 : 1 + (j / 6 + k / 5) % 4);
      const VoxelFaces per_voxel = exposed_faces(occ, g, filter);
      const VoxelFaces merged = merged_faces(occ, g, filter, {0, 0, 0}, g.dims);
      QVERIFY(merged.face_count() < per_voxel.face_count() / 2);
      QCOMPARE(merged.voxel_faces, per_voxel.face_count());
      QVERIFY(unit_faces({&merged}, g) == unit_faces({&per_voxel}, g));
      // Merged in two halves: each half's quads stay inside it.
      const VoxelFaces left = merged_faces(occ, g, filter, {0, 0, 0}, {16, 29, 21});
      const VoxelFaces right = merged_faces(occ, g, filter, {16, 0, 0}, {37, 29, 21});
      QVERIFY(unit_faces({&left, &right}, g) == unit_faces({&per_voxel}, g));
    }
  }

  void points_project_through_the_calibration() {
    Calibration c;
    c.camera = CameraModel::rellis().scaled_to(480, 300);
    c.camera_to_lidar = default_camera_to_lidar();
    // 10 m ahead of the camera (−X of the os1 frame), on its axis: the principal point.
    const Eigen::Vector3d ahead = c.camera_to_lidar * Eigen::Vector3d(0, 0, 10);
    const auto projected = project_to_image({ahead, Eigen::Vector3d(10, 0, 0)}, c);
    QCOMPARE(projected.size(), size_t(1));  // the point behind the camera is dropped
    QCOMPARE(projected[0].source, 0u);
    QVERIFY(std::abs(projected[0].u - c.camera.cx) < 1e-3 && std::abs(projected[0].v - c.camera.cy) < 1e-3);
    QVERIFY(std::abs(projected[0].depth - 10.0f) < 1e-4f);
  }
};

QTEST_APPLESS_MAIN(TestVoxelGeometry)
#include "test_voxel_geometry.moc"
