// Prints the 3D view's speed under the current OpenGL (Mesa llvmpipe under
// Xvfb in CI): frame time at 1280×800 for a scan's truth voxels and for a
// dense random grid, time to switch scans (read scan + grid, rebuild layers),
// and time to pick the voxel under the cursor.
//   bench_render SEQUENCE_DIR     (a synthetic sequence with wildocc_truth/)
// BENCH_RENDER_SIZE=WxH renders at another size (the fragments' share of a
// frame), BENCH_RENDER_RANDOM_FRAMES=N times N frames of the random grid.
#include <sys/resource.h>
#include <QApplication>
#include <QElapsedTimer>
#include <QTest>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "core/formats/occupancy_io.h"
#include "core/ontology/ontology.h"
#include "core/rellis/sequence.h"
#include "core/synth/synth_sequence.h"
#include "widgets/views/opengl_setup.h"
#include "widgets/views/scene_view.h"

using namespace wildocc;

// Render only, no read-back: what an interactive frame costs.
static double frame_ms(SceneView& view, int frames) {
  view.render_frame();
  QElapsedTimer timer;
  timer.start();
  for (int f = 0; f < frames; ++f) view.render_frame();
  return static_cast<double>(timer.nsecsElapsed()) / 1e6 / frames;
}

// BENCH_RENDER_RANDOM_FRAMES=N times N frames of the random grid (default 3):
// enough of them for a profiler to see where its frame goes.
static int random_frames() {
  const char* n = std::getenv("BENCH_RENDER_RANDOM_FRAMES");
  return n ? std::max(1, std::atoi(n)) : 3;
}

// Frames as an interactive user asks for them, apart in time rather than back
// to back: the mean time and the page faults a frame (after one frame that
// uploads what changed, as frame_ms).
static std::pair<double, double> spaced_frame_ms(SceneView& view, int frames, int gap_ms) {
  view.render_frame();
  double ms = 0;
  long faults = 0;
  for (int f = 0; f < frames; ++f) {
    QTest::qSleep(gap_ms);
    rusage before{}, after{};
    getrusage(RUSAGE_SELF, &before);
    QElapsedTimer timer;
    timer.start();
    view.render_frame();
    ms += static_cast<double>(timer.nsecsElapsed()) / 1e6;
    getrusage(RUSAGE_SELF, &after);
    faults += after.ru_minflt - before.ru_minflt;
  }
  return {ms / frames, static_cast<double>(faults) / frames};
}

// About 200 k voxels of what a volumetric label of an off-road scene holds:
// solid rolling ground (its top in patches of three classes, "other" below),
// trunks and ellipsoid crowns, bushes. Worst case for merging is the random grid.
static OccupancyGrid dense_terrain(const GridSpec& spec) {
  OccupancyGrid grid(spec.dims);
  const int ni = spec.dims[0], nj = spec.dims[1], nk = spec.dims[2];
  auto ground = [](int i, int j) { return static_cast<int>(17 + 3 * std::sin(i / 9.0) + 2 * std::cos(j / 7.0)); };
  for (int i = 0; i < ni; ++i)
    for (int j = 0; j < nj; ++j) {
      const int top = std::min(nk - 1, ground(i, j));
      const double patch = std::sin(i / 11.0) * std::cos(j / 13.0);
      const uint8_t surface = patch > 0.2 ? 1 : patch < -0.3 ? 6 : 7;
      for (int k = 0; k < top; ++k) grid.set(i, j, k, 8);
      grid.set(i, j, top, surface);
    }
  std::mt19937 rng(11);
  for (int n = 0; n < 45; ++n) {
    const int ci = static_cast<int>(rng() % ni), cj = static_cast<int>(rng() % nj);
    const bool tree = n % 3 != 0;
    const int base = ground(ci, cj), r = tree ? 4 + static_cast<int>(rng() % 3) : 2 + static_cast<int>(rng() % 2);
    const int ck = base + (tree ? 10 : r);
    if (tree)
      for (int k = base; k < ck && k < nk; ++k) grid.set(ci, cj, k, 2);
    for (int i = ci - r; i <= ci + r; ++i)
      for (int j = cj - r; j <= cj + r; ++j)
        for (int k = ck - r; k <= ck + r; ++k)
          if (grid.contains(i, j, k) && (i - ci) * (i - ci) + (j - cj) * (j - cj) + 2 * (k - ck) * (k - ck) <= r * r)
            grid.set(i, j, k, tree ? 2 : 3);
  }
  return grid;
}

int main(int argc, char** argv) {
  configure_opengl_surface();
  QApplication app(argc, argv);
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench_render SEQUENCE_DIR\n");
    return 2;
  }
  const Sequence seq = Sequence::open(argv[1]);
  const Ontology& ontology = Ontology::default_ontology();
  const GridSpec spec;
  SceneView view;
  int width = 1280, height = 800;
  if (const char* size = std::getenv("BENCH_RENDER_SIZE")) std::sscanf(size, "%dx%d", &width, &height);
  view.resize(width, height);
  view.show();
  if (!QTest::qWaitForWindowExposed(&view)) return 1;

  const size_t scan_index = seq.size() / 2;
  OccupancyGrid truth = read_occupancy(synth::truth_path(seq.root(), seq.frame(scan_index)), OccupancyFormat::Occ3D, spec, ontology);
  view.show_scan(seq.load_scan(scan_index), spec, ontology);
  view.show_voxels(&truth, spec, occupancy_palette(ontology));
  view.set_points_visible(false);
  std::printf("truth grid: %zu occupied voxels, %zu exposed faces in %zu quads: %.1f ms a frame at %dx%d\n",
              truth.occupied_count(), view.voxel_face_count(), view.voxel_quad_count(), frame_ms(view, 10),
              width, height);
  view.set_points_visible(true);
  const auto [spaced_ms, spaced_faults] = spaced_frame_ms(view, 10, 100);
  std::printf(
      "  with the scan's %zu points, frames 100 ms apart: %.1f ms a frame, %.0f page faults a frame\n",
      view.point_count(), spaced_ms, spaced_faults);
  std::printf("  with the scan's %zu points: %.1f ms a frame\n", view.point_count(), frame_ms(view, 10));

  // A dense grid with a scene's structure: the truth made solid below its
  // surface (each column filled up to its highest voxel with that voxel's
  // class), as volumetric occupancy datasets label the ground.
  OccupancyGrid solid = truth;
  for (int i = 0; i < spec.dims[0]; ++i)
    for (int j = 0; j < spec.dims[1]; ++j)
      for (int k = spec.dims[2] - 1; k >= 0; --k)
        if (solid.at(i, j, k) != kEmpty && solid.at(i, j, k) != kIgnore) {
          for (int below = k - 1; below >= 0; --below)
            if (solid.at(i, j, below) == kEmpty) solid.set(i, j, below, solid.at(i, j, below + 1));
          break;
        }
  view.set_points_visible(false);
  view.show_voxels(&solid, spec, occupancy_palette(ontology));
  std::printf("the truth made solid below its surface: %zu voxels, %zu faces in %zu quads: %.1f ms a frame\n",
              solid.occupied_count(), view.voxel_face_count(), view.voxel_quad_count(), frame_ms(view, 5));

  const OccupancyGrid terrain = dense_terrain(spec);
  view.show_voxels(&terrain, spec, occupancy_palette(ontology));
  std::printf("a dense off-road volume (solid terrain, patches, crowns): %zu voxels, %zu faces in %zu quads: %.1f ms a frame\n",
              terrain.occupied_count(), view.voxel_face_count(), view.voxel_quad_count(), frame_ms(view, 5));

  OccupancyGrid dense(spec.dims);
  std::mt19937 rng(7);
  for (auto& l : dense.labels()) l = rng() % 2 ? static_cast<uint8_t>(1 + rng() % 8) : 0;
  view.show_voxels(&dense, spec, occupancy_palette(ontology));
  std::printf("random half-full 100x100x40 grid: %zu voxels, %zu faces in %zu quads: %.1f ms a frame\n",
              dense.occupied_count(), view.voxel_face_count(), view.voxel_quad_count(),
              frame_ms(view, random_frames()));
  view.set_interacting(true);
  std::printf("  while the camera moves (its coarse stand-in, %zu faces): %.1f ms a frame\n", view.layers().light_face_count(),
              frame_ms(view, 10));
  view.set_interacting(false);

  QElapsedTimer timer;
  const int switches = 20;
  timer.start();
  OccupancyGrid grid;
  for (int s = 0; s < switches; ++s) {
    const size_t i = static_cast<size_t>(s) % seq.size();
    grid = read_occupancy(synth::truth_path(seq.root(), seq.frame(i)), OccupancyFormat::Occ3D, spec, ontology);
    view.show_scan(seq.load_scan(i), spec, ontology);
    view.show_voxels(&grid, spec, occupancy_palette(ontology));
    view.render_frame();  // the one render the view schedules for the changes
  }
  std::printf("switch scans (read scan + truth grid, rebuild layers, render): %.1f ms each\n",
              static_cast<double>(timer.nsecsElapsed()) / 1e6 / switches);

  view.show_voxels(&truth, spec, occupancy_palette(ontology));
  view.grab_frame();
  int hits = 0, picks = 0;
  timer.restart();
  for (int y = 0; y < height; y += 40)
    for (int x = 0; x < width; x += 40, ++picks) hits += view.pick({x, y}).has_value();
  std::printf("pick: %.3f ms each (%d picks, %d on a voxel)\n", static_cast<double>(timer.nsecsElapsed()) / 1e6 / picks,
              picks, hits);
  return 0;
}
