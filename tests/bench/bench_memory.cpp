// Prints the studio's memory as a reviewer steps through a sequence: the real
// window (1280×800), its labels folder open, show_scan(i) and the event loop
// for each scan in turn, the resident set size (/proc/self/statm) and the
// label editor's held scans every 50 scans, and the mean time of a step.
// With EDIT=K, every K-th scan gets a box relabelled and the edits are saved
// every 10 scans (the "editing and saving" run). KEEP=N: see below.
//   bench_memory SEQUENCE_DIR LABELS_DIR [SCANS]
#include <QApplication>
#include <QElapsedTimer>
#include <QSettings>
#include <QStandardPaths>
#include <QTest>
#include <cstdio>
#include <cstdlib>

#include "app/studio/label_editor.h"
#include "app/studio/main_window.h"
#include "tests/support/test_support.h"
#include "widgets/views/opengl_setup.h"

using namespace wildocc;


int main(int argc, char** argv) {
  configure_opengl_surface();
  QApplication app(argc, argv);
  if (argc < 3) {
    std::fprintf(stderr, "usage: bench_memory SEQUENCE_DIR LABELS_DIR [SCANS]\n");
    return 2;
  }
  // KEEP=N: the editor keeps N clean scans (the setting studio/edited_scans_kept;
  // a huge N is the studio before issue 38). Settings in test mode, away from the user's.
  QStandardPaths::setTestModeEnabled(true);
  QSettings().clear();
  if (const char* keep = std::getenv("KEEP")) QSettings().setValue("studio/edited_scans_kept", std::atoi(keep));
  MainWindow window;
  window.resize(1280, 800);
  window.show();
  if (!QTest::qWaitForWindowExposed(&window)) return 1;
  if (window.open_sequence(argv[1], false)) return 1;
  if (window.open_labels(argv[2], false)) return 1;
  const int n = std::min(argc > 3 ? std::atoi(argv[3]) : 400, static_cast<int>(window.sequence()->size()));
  const int edit_every = std::getenv("EDIT") ? std::atoi(std::getenv("EDIT")) : 0;
  window.show_scan(0);
  QTest::qWait(300);
  const double start = test::resident_mb();
  std::printf("scans %d, edit every %d: RSS at start %.0f MB\n", n, edit_every, start);
  QElapsedTimer timer;
  double stepping = 0;
  int edited = 0;
  for (int s = 1; s < n; ++s) {
    timer.restart();
    window.show_scan(s);
    QApplication::processEvents();
    stepping += static_cast<double>(timer.nsecsElapsed()) / 1e6;
    if (edit_every > 0 && s % edit_every == 0) {
      window.set_clip_box(std::make_pair(VoxelIndex{10, 10, 0}, VoxelIndex{30, 30, 39}));
      window.edit_box(false);
      ++edited;
      if (edited % 10 == 0) window.save_labels();
    }
    if (s % 50 == 0 || s == n - 1)
      std::printf("after %3d scans: RSS %.0f MB (+%.0f), editor holds %zu scans, %zu dirty; step %.1f ms mean\n", s, test::resident_mb(),
                  test::resident_mb() - start, window.editor().held_scans(), window.editor().dirty_scans().size(), stepping / s);
  }
  return 0;
}
