// Exact voxel traversal (core/grid/voxel_traversal.h): hand-built cases where
// every voxel's answer is known, and random segments against a brute-force
// reference (each voxel the segment's points fall in, sampled finely).
#include <QtTest/QtTest>

#include <random>
#include <set>

#include "core/grid/voxel_traversal.h"

using namespace wildocc;

namespace {
using Voxels = std::vector<VoxelIndex>;

Voxels traversed(const VoxelIndex& dims, Eigen::Vector3d from, Eigen::Vector3d to) {
  Voxels out;
  traverse_voxels(dims, VoxelSegment{from, to}, [&](int i, int j, int k) { out.push_back({i, j, k}); });
  return out;
}

// The voxels holding a sampled point of the segment (half-open), end included.
std::set<VoxelIndex> sampled(const VoxelIndex& dims, const Eigen::Vector3d& from, const Eigen::Vector3d& to, int samples) {
  std::set<VoxelIndex> out;
  for (int n = 0; n <= samples; ++n) {
    const Eigen::Vector3d p = from + (to - from) * (double(n) / samples);
    const VoxelIndex v{int(std::floor(p.x())), int(std::floor(p.y())), int(std::floor(p.z()))};
    if (v[0] >= 0 && v[1] >= 0 && v[2] >= 0 && v[0] < dims[0] && v[1] < dims[1] && v[2] < dims[2]) out.insert(v);
  }
  return out;
}

bool neighbours(const VoxelIndex& a, const VoxelIndex& b) {
  return std::abs(a[0] - b[0]) <= 1 && std::abs(a[1] - b[1]) <= 1 && std::abs(a[2] - b[2]) <= 1 && a != b;
}
}  // namespace

class TestVoxelTraversal : public QObject {
  Q_OBJECT

 private slots:
  // A wall at x = 5 in front of a post at x = 8: rays from x = 0.5 that end on
  // the wall pass every voxel before it and end in the wall's, never the post's.
  void a_ray_ending_on_a_wall_never_reaches_the_post_behind_it() {
    const VoxelIndex dims{10, 3, 3};
    const Voxels v = traversed(dims, {0.5, 1.5, 1.5}, {5.2, 1.5, 1.5});
    QCOMPARE(v, (Voxels{{0, 1, 1}, {1, 1, 1}, {2, 1, 1}, {3, 1, 1}, {4, 1, 1}, {5, 1, 1}}));
    // Ending exactly on the wall's face x = 5: that point is the wall voxel's (half-open).
    QCOMPARE(traversed(dims, {0.5, 1.5, 1.5}, {5.0, 1.5, 1.5}).back(), (VoxelIndex{5, 1, 1}));
    // Going the other way, ending exactly on x = 5 stays in voxel 5.
    QCOMPARE(traversed(dims, {9.5, 1.5, 1.5}, {5.0, 1.5, 1.5}).back(), (VoxelIndex{5, 1, 1}));
  }

  // Along the edge y = 1, z = 1: its points are in the voxels above both planes.
  void a_ray_along_a_voxel_edge_belongs_to_the_voxels_above_it() {
    const Voxels v = traversed({4, 3, 3}, {0.25, 1.0, 1.0}, {3.75, 1.0, 1.0});
    QCOMPARE(v, (Voxels{{0, 1, 1}, {1, 1, 1}, {2, 1, 1}, {3, 1, 1}}));
  }

  // Through the corner (1, 1, 1) on the diagonal: straight from voxel 0 to 1
  // in every axis, not through a neighbour the ray only touches.
  void a_ray_through_a_corner_steps_across_it_at_once() {
    QCOMPARE(traversed({3, 3, 3}, {0.5, 0.5, 0.5}, {2.5, 2.5, 2.5}), (Voxels{{0, 0, 0}, {1, 1, 1}, {2, 2, 2}}));
    QCOMPARE(traversed({3, 3, 1}, {0.5, 0.5, 0.5}, {1.5, 1.5, 0.5}), (Voxels{{0, 0, 0}, {1, 1, 0}}));
  }

  // Rays from far outside (the sensor of another scan of the window) are
  // clipped to the grid; a ray that misses it visits nothing.
  void rays_are_clipped_to_the_grid() {
    const VoxelIndex dims{4, 4, 4};
    QCOMPARE(traversed(dims, {-10, 0.5, 0.5}, {1.5, 0.5, 0.5}), (Voxels{{0, 0, 0}, {1, 0, 0}}));
    QCOMPARE(traversed(dims, {10, 0.5, 0.5}, {2.5, 0.5, 0.5}), (Voxels{{3, 0, 0}, {2, 0, 0}}));
    QCOMPARE(traversed(dims, {-10, 0.5, 0.5}, {10, 0.5, 0.5}).size(), size_t(4));
    QVERIFY(traversed(dims, {-10, 5, 0.5}, {10, 5, 0.5}).empty());
    QVERIFY(traversed(dims, {-10, 4.0, 0.5}, {10, 4.0, 0.5}).empty());  // in the max face: outside
    QCOMPARE(traversed(dims, {-10, 0.0, 0.5}, {10, 0.0, 0.5}).size(), size_t(4));  // in the min face: inside
    QVERIFY(traversed(dims, {-1, -1, 0.5}, {0.0, 0.0, 0.5}).size() == 1);  // ends on the grid's corner
    QVERIFY(traversed(dims, {-1, 1, 0.5}, {1, -1, 0.5}).empty());  // touches the corner, ends outside
  }

  // Random segments, many starting outside: the visit is the set of voxels
  // their points fall in (sampling may miss a voxel only clipped at a
  // corner: then it must neighbour the previous one), in order, each once.
  void random_segments_visit_the_voxels_their_points_fall_in() {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> coordinate(-3, 13);
    const VoxelIndex dims{10, 8, 6};
    size_t rays = 0, voxels = 0;
    for (int n = 0; n < 3000; ++n) {
      const Eigen::Vector3d from(coordinate(rng), coordinate(rng), coordinate(rng));
      const Eigen::Vector3d to(coordinate(rng), coordinate(rng), coordinate(rng));
      const Voxels v = traversed(dims, from, to);
      const std::set<VoxelIndex> unique(v.begin(), v.end());
      QCOMPARE(unique.size(), v.size());
      for (size_t m = 1; m < v.size(); ++m) QVERIFY(neighbours(v[m - 1], v[m]));
      const std::set<VoxelIndex> reference = sampled(dims, from, to, 200000);
      for (const VoxelIndex& r : reference) QVERIFY2(unique.count(r), "a voxel the segment's points fall in was not visited");
      // Visited but not sampled: only pieces shorter than the sampling step.
      QVERIFY(unique.size() <= reference.size() + 2);
      rays += !v.empty();
      voxels += v.size();
    }
    QVERIFY(rays > 500);
    qInfo("%zu segments inside the grid, %zu voxels visited", rays, voxels);
  }

  void metres_follow_the_grid_spec() {
    const GridSpec g = GridSpec::from_range({-2, -2, -1, 2, 2, 1}, 0.2);
    std::vector<size_t> visited;
    traverse_voxels(g, Eigen::Vector3d(-1.95, 0.05, 0.05), Eigen::Vector3d(-1.45, 0.05, 0.05),
                    [&](int i, int j, int k) { visited.push_back(g.linear_index(i, j, k)); });
    QCOMPARE(visited, (std::vector<size_t>{g.linear_index(0, 10, 5), g.linear_index(1, 10, 5), g.linear_index(2, 10, 5)}));
  }
};

QTEST_GUILESS_MAIN(TestVoxelTraversal)
#include "test_voxel_traversal.moc"
