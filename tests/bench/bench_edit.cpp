// Prints the time from a brush dab to the updated frame, through the real
// studio window: a mouse move over the 3D view → the brush's voxels → the
// edit → the view's faces rebuilt → rendered. On a generated scan grid and
// on a dense, half-full 100×100×40 grid (1280×800 window, current OpenGL).
//   bench_edit SEQUENCE_DIR LABELS_DIR      (LABELS_DIR is copied, not changed)
#include <QApplication>
#include <QElapsedTimer>
#include <QMouseEvent>
#include <QTemporaryDir>
#include <QTest>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <random>

#include "app/studio/edit_tools.h"
#include "app/studio/label_editor.h"
#include "app/studio/main_window.h"
#include "core/editing/edited_labels.h"
#include "core/formats/occupancy_io.h"
#include "core/ontology/ontology.h"
#include "widgets/views/opengl_setup.h"
#include "widgets/views/scene_view.h"

using namespace wildocc;
namespace fs = std::filesystem;

namespace {
struct Stroke {
  std::vector<double> ms;
  size_t voxels = 0;
  size_t focus_faces = 0, light_faces = 0;  // drawn at the last dab, if the view drew a stroke light
  double release_ms = 0;                    // the button's release to its frame
};

Stroke stroke(MainWindow& window) {
  QWidget* view = window.scene_view()->findChild<QWidget*>();
  const OccupancyGrid before = window.editor().grid(0);
  const QPoint start(view->width() / 4, view->height() * 2 / 3);
  QTest::mousePress(view, Qt::LeftButton, Qt::NoModifier, start);
  Stroke s;
  for (int n = 1; n <= 30; ++n) {
    const QPoint p = start + QPoint(n * view->width() / 60, 0);
    QMouseEvent move(QEvent::MouseMove, p, view->mapToGlobal(p), Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
    QElapsedTimer timer;
    timer.start();
    QApplication::sendEvent(view, &move);  // dab, edit, rebuild, render: all synchronous
    s.ms.push_back(static_cast<double>(timer.nsecsElapsed()) / 1e6);
  }
  s.focus_faces = window.scene_view()->layers().focus_face_count();
  s.light_faces = window.scene_view()->layers().light_face_count();
  QElapsedTimer release;
  release.start();
  QTest::mouseRelease(view, Qt::LeftButton, Qt::NoModifier, start + QPoint(view->width() / 2, 0));
  s.release_ms = static_cast<double>(release.nsecsElapsed()) / 1e6;
  const OccupancyGrid& after = window.editor().grid(0);
  for (size_t v = 0; v < after.size(); ++v) s.voxels += after.labels()[v] != before.labels()[v];
  return s;
}

void report(const char* what, MainWindow& window, Stroke s) {
  std::sort(s.ms.begin(), s.ms.end());
  double total = 0;
  for (double t : s.ms) total += t;
  std::printf("%s: %zu occupied voxels, %zu faces; brush dab to updated frame: median %.1f ms, mean %.1f ms, max %.1f ms (%zu voxels painted)\n",
              what, window.shown_grid()->occupied_count(), window.scene_view()->voxel_face_count(), s.ms[s.ms.size() / 2],
              total / s.ms.size(), s.ms.back(), s.voxels);
  if (window.scene_view()->layers().stroking() || s.focus_faces > 0)
    std::printf("  drawn during the stroke: %zu faces at full resolution, %zu of the stand-in\n",
                s.focus_faces, s.light_faces);
  std::printf("  release to frame: %.1f ms\n", s.release_ms);
  QElapsedTimer timer;
  timer.start();
  for (int f = 0; f < 5; ++f) window.scene_view()->render_frame();
  std::printf("  of which a render alone: %.1f ms\n", static_cast<double>(timer.nsecsElapsed()) / 1e6 / 5);
}
}  // namespace

int main(int argc, char** argv) {
  configure_opengl_surface();
  QApplication app(argc, argv);
  if (argc < 3) {
    std::fprintf(stderr, "usage: bench_edit SEQUENCE_DIR LABELS_DIR\n");
    return 2;
  }
  QTemporaryDir tmp;
  const fs::path labels = fs::path(tmp.path().toStdString()) / "labels";
  fs::copy(argv[2], labels, fs::copy_options::recursive);
  MainWindow window;
  window.resize(1280, 800);
  window.show();
  if (!QTest::qWaitForWindowExposed(&window)) return 1;
  if (window.open_sequence(argv[1], false) || window.open_labels(QString::fromStdString(labels.string()), false)) return 1;
  window.edit_tools().set_tool(EditTool::Paint);
  window.edit_tools().set_radius(3);
  window.edit_tools().set_label(Ontology::default_ontology().find_occupancy("bush")->id);
  window.scene_view()->grab_frame();
  report("generated scan grid", window, stroke(window));

  // A dense grid in place of scan 0's file (the first stroke saved: the studio opens nothing over unsaved edits).
  if (!window.save_labels()) return 1;
  const GridSpec spec = GridSpec::paper_default();
  OccupancyGrid dense(spec.dims);
  std::mt19937 rng(7);
  for (auto& l : dense.labels()) l = rng() % 2 ? static_cast<uint8_t>(1 + rng() % 8) : 0;
  write_occupancy(edited_path(labels, window.sequence()->frame(0)), dense, OccupancyFormat::WildOcc, spec,
                  Ontology::default_ontology());
  window.open_labels(QString::fromStdString(labels.string()), false);
  window.show_scan(0);
  window.scene_view()->grab_frame();
  report("dense half-full 100x100x40 grid", window, stroke(window));
  return 0;
}
