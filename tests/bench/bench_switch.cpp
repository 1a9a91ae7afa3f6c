// Prints the time of a scan switch in the real studio window (1280×800,
// current OpenGL): show_scan(i) and the event loop until the frame is drawn,
// stepping forward through the sequence as a user does with the arrow key,
// then back over the same scans. With a labels folder, its layer is shown.
//   bench_switch SEQUENCE_DIR [LABELS_DIR]
#include <QApplication>
#include <QElapsedTimer>
#include <QTest>
#include <algorithm>
#include <cstdio>
#include <vector>

#include "app/studio/main_window.h"
#include "widgets/views/scene_view.h"
#include "widgets/views/opengl_setup.h"

using namespace wildocc;

namespace {
struct Timing {
  double median = 0, mean = 0, max = 0;
  double update = 0;  // mean of show_scan alone: reading and rebuilding, before the event loop draws
  double renders = 0;  // of the 3D view, per switch
};

Timing time_switches(MainWindow& window, const std::vector<int>& scans) {
  std::vector<double> ms;
  double update = 0;
  const size_t renders_before = window.scene_view()->render_count();
  for (int scan : scans) {
    QElapsedTimer timer;
    timer.start();
    window.show_scan(scan);
    update += static_cast<double>(timer.nsecsElapsed()) / 1e6;
    QApplication::processEvents();  // deferred renders and repaints
    ms.push_back(static_cast<double>(timer.nsecsElapsed()) / 1e6);
    // The user looks at the scan for a moment: what runs in the background may run.
    QTest::qWait(150);
  }
  Timing t;
  t.update = update / static_cast<double>(ms.size());
  t.renders = static_cast<double>(window.scene_view()->render_count() - renders_before) / static_cast<double>(ms.size());
  for (double m : ms) t.mean += m / static_cast<double>(ms.size());
  std::sort(ms.begin(), ms.end());
  t.median = ms[ms.size() / 2];
  t.max = ms.back();
  return t;
}
}  // namespace

int main(int argc, char** argv) {
  configure_opengl_surface();
  QApplication app(argc, argv);
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench_switch SEQUENCE_DIR [LABELS_DIR]\n");
    return 2;
  }
  MainWindow window;
  window.resize(1280, 800);
  window.show();
  if (!QTest::qWaitForWindowExposed(&window)) return 1;
  if (window.open_sequence(argv[1], false)) return 1;
  if (argc > 2 && window.open_labels(argv[2], false)) return 1;
  window.show_scan(0);
  QTest::qWait(200);
  const int n = std::min(21, static_cast<int>(window.sequence()->size()));
  std::vector<int> forward, back;
  for (int s = 1; s < n; ++s) forward.push_back(s);
  for (int s = n - 2; s >= 0; --s) back.push_back(s);
  const Timing f = time_switches(window, forward);
  const Timing b = time_switches(window, back);
  std::printf("scan switch, %d scans forward (next scan): median %.1f ms, mean %.1f ms (show_scan %.1f, drawing the rest), max %.1f ms; %.1f renders of the 3D view\n",
              n - 1, f.median, f.mean, f.update, f.max, f.renders);
  std::printf("scan switch, back over them: median %.1f ms, mean %.1f ms (show_scan %.1f), max %.1f ms; %.1f renders\n", b.median,
              b.mean, b.update, b.max, b.renders);
  // What the drawing is made of.
  QElapsedTimer timer;
  timer.start();
  for (int f = 0; f < 10; ++f) window.scene_view()->render_frame();
  const double render_ms = static_cast<double>(timer.nsecsElapsed()) / 1e6 / 10;
  timer.restart();
  for (int f = 0; f < 10; ++f) {
    window.update();
    QApplication::processEvents();
  }
  std::printf("of which one 3D render: %.1f ms; composing the whole window on screen: %.1f ms\n", render_ms,
              static_cast<double>(timer.nsecsElapsed()) / 1e6 / 10);
  return 0;
}
