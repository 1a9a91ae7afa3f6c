// Exposed faces and ray picking on a grid, and camera projection: the view
// and pick logic, testable without a GPU.
#include <QtTest/QtTest>

#include "core/grid/grid_lod.h"
#include "core/grid/voxel_geometry.h"
#include "core/rellis/projection.h"
#include "tests/support/test_support.h"

using namespace wildocc;

namespace {
GridSpec grid() { return GridSpec::from_range({0, -1, -1, 2, 1, 1}, 0.2); }  // 10×10×10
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
