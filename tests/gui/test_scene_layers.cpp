// SceneLayers' voxel layer across edits and brush strokes: the faces it
// holds match core's full rebuild, a heavy grid's stroke draws its changed
// chunks at full resolution over the stand-in without them, and the end of
// the stroke brings the full grid back. No rendering: nothing needs a display.
#include <QtTest/QtTest>

#include <random>
#include <set>

#include "core/grid/grid_lod.h"
#include "core/ontology/ontology.h"
#include "widgets/views/scene_layers.h"

using namespace wildocc;

namespace {
OccupancyGrid half_full(const GridSpec& spec) {
  OccupancyGrid grid(spec.dims);
  std::mt19937 rng(5);
  for (auto& l : grid.labels()) l = rng() % 2 ? static_cast<uint8_t>(1 + rng() % 8) : 0;
  return grid;
}

// A brush-like ball of `label` around `c`, voxels on several chunks' borders.
std::vector<VoxelIndex> paint_ball(OccupancyGrid& grid, VoxelIndex c, int r, uint8_t label) {
  std::vector<VoxelIndex> changed;
  for (int i = c[0] - r; i <= c[0] + r; ++i)
    for (int j = c[1] - r; j <= c[1] + r; ++j)
      for (int k = c[2] - r; k <= c[2] + r; ++k)
        if (grid.contains(i, j, k) &&
            (i - c[0]) * (i - c[0]) + (j - c[1]) * (j - c[1]) + (k - c[2]) * (k - c[2]) <= r * r &&
            grid.at(i, j, k) != label) {
          grid.set(i, j, k, label);
          changed.push_back({i, j, k});
        }
  return changed;
}

// Chunk boxes [lo, hi) holding any of `voxels`.
std::set<std::pair<VoxelIndex, VoxelIndex>> chunk_boxes(const GridSpec& spec,
                                                        const std::vector<VoxelIndex>& voxels) {
  const int n = SceneLayers::kChunk;
  std::set<std::pair<VoxelIndex, VoxelIndex>> out;
  for (const VoxelIndex& v : voxels) {
    VoxelIndex lo, hi;
    for (int a = 0; a < 3; ++a) {
      lo[a] = v[a] / n * n;
      hi[a] = std::min(lo[a] + n, spec.dims[a]);
    }
    out.insert({lo, hi});
  }
  return out;
}
}  // namespace

class TestSceneLayers : public QObject {
  Q_OBJECT
 private slots:
  void a_heavy_grids_stroke_draws_its_chunks_in_full_over_the_stand_in() {
    const GridSpec spec = GridSpec::paper_default();
    const Palette palette = occupancy_palette(Ontology::default_ontology());
    VoxelFilter filter;
    filter.visible[4] = false;
    OccupancyGrid grid = half_full(spec);
    SceneLayers layers;
    layers.set_voxels(&grid, spec, palette, filter);
    QCOMPARE(layers.voxel_face_count(), exposed_faces(grid, spec, filter).face_count());
    QVERIFY(layers.voxel_face_count() > SceneLayers::kLightFaces);

    layers.begin_stroke();
    QVERIFY(layers.stroking());
    QCOMPARE(layers.focus_face_count(), size_t(0));
    std::vector<VoxelIndex> changed = paint_ball(grid, {16, 24, 8}, 3, 3);  // across chunk corners
    const std::vector<VoxelIndex> second = paint_ball(grid, {40, 24, 39}, 2, 0);
    changed.insert(changed.end(), second.begin(), second.end());
    layers.set_voxels(&grid, spec, palette, filter);
    QCOMPARE(layers.voxel_face_count(), exposed_faces(grid, spec, filter).face_count());
    size_t focus = 0;
    CoarseGrid stand_in = coarsen(grid, spec, filter, 2);
    for (const auto& [lo, hi] : chunk_boxes(spec, changed)) {
      focus += exposed_faces(grid, spec, filter, lo, hi).face_count();
      for (int i = lo[0] / 2; i < (hi[0] + 1) / 2; ++i)
        for (int j = lo[1] / 2; j < (hi[1] + 1) / 2; ++j)
          for (int k = lo[2] / 2; k < (hi[2] + 1) / 2; ++k) stand_in.grid.set(i, j, k, kEmpty);
    }
    QCOMPARE(layers.focus_face_count(), focus);
    QCOMPARE(layers.light_face_count(), exposed_faces(stand_in.grid, stand_in.spec, {}).face_count());

    layers.end_stroke();
    QVERIFY(!layers.stroking());
    QCOMPARE(layers.focus_face_count(), size_t(0));
    layers.set_interacting(true);  // the whole stand-in again, with the stroke's voxels
    const CoarseGrid whole = coarsen(grid, spec, filter, 2);
    QCOMPARE(layers.light_face_count(), exposed_faces(whole.grid, whole.spec, {}).face_count());
    layers.set_interacting(false);

    filter.k_max = 20;  // another filter: everything rebuilt
    layers.set_voxels(&grid, spec, palette, filter);
    QCOMPARE(layers.voxel_face_count(), exposed_faces(grid, spec, filter).face_count());
    layers.set_voxels(nullptr, spec, palette, filter);
    QCOMPARE(layers.voxel_face_count(), size_t(0));
  }

  void a_light_grid_is_drawn_in_full_during_a_stroke() {
    const GridSpec spec = GridSpec::paper_default();
    const Palette palette = occupancy_palette(Ontology::default_ontology());
    OccupancyGrid grid(spec.dims);
    for (int i = 0; i < 100; ++i)
      for (int j = 0; j < 100; ++j) grid.set(i, j, 3, 1);  // a floor: 20 k faces
    SceneLayers layers;
    layers.set_voxels(&grid, spec, palette, {});
    layers.begin_stroke();
    paint_ball(grid, {50, 50, 4}, 3, 2);
    layers.set_voxels(&grid, spec, palette, {});
    QCOMPARE(layers.voxel_face_count(), exposed_faces(grid, spec, {}).face_count());
    layers.set_interacting(true);
    QCOMPARE(layers.light_face_count(), size_t(0));  // no stand-in for a light grid
    layers.end_stroke();
  }
};

QTEST_MAIN(TestSceneLayers)
#include "test_scene_layers.moc"
