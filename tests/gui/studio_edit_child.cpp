// A studio that a test kills: `studio_edit_child edit SEQ LABELS` makes an
// edit through the real window and its journal timer, prints JOURNALED when
// the journal is on disk, and runs on; `studio_edit_child save SEQ LABELS`
// saves two alternating edits of scan 0 over and over, printing SAVED n;
// `studio_edit_child hold SEQ LABELS SCAN` edits scan SCAN and keeps it
// unsaved (its lock held: a second labeller), printing HELD, then saves when
// a line "save" comes on stdin, prints SAVED and exits.
#include <QApplication>
#include <QSocketNotifier>
#include <QTimer>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "app/studio/label_editor.h"
#include "app/studio/main_window.h"
#include "core/editing/edited_labels.h"
#include "core/editing/voxel_selection.h"
#include "core/ontology/ontology.h"
#include "widgets/views/opengl_setup.h"

using namespace wildocc;

int main(int argc, char** argv) {
  configure_opengl_surface();
  QApplication app(argc, argv);
  if (argc != 4 && argc != 5) {
    std::fprintf(stderr, "usage: studio_edit_child edit|save SEQ LABELS | hold SEQ LABELS SCAN\n");
    return 2;
  }
  const std::string mode = argv[1];
  MainWindow window;
  if (window.open_sequence(argv[2], false) || window.open_labels(argv[3], false)) return 1;
  LabelEditor& editor = window.editor();
  const GridSpec spec = GridSpec::paper_default();
  // Scan 0, every occupied voxel in the nearer half: relabelled to "other", or back.
  const auto box = select_box(spec, {0, 0, 0}, {49, 99, 39});
  const size_t scan = argc == 5 ? std::stoul(argv[4]) : 0;
  const auto edit_to = [&](uint8_t label) {
    editor.apply({{scan, make_label_edit(editor.grid(scan), box, label, {}, true)}}, "child edit");
  };
  if (mode == "hold") {
    edit_to(8);
    std::printf("HELD\n");
    std::fflush(stdout);
    auto* input = new QSocketNotifier(STDIN_FILENO, QSocketNotifier::Read, &app);
    QObject::connect(input, &QSocketNotifier::activated, [&] {
      char line[64] = {};
      if (::read(STDIN_FILENO, line, sizeof line - 1) <= 0 || std::string(line).rfind("save", 0) == 0) {
        const bool saved = window.save_labels();
        std::printf(saved ? "SAVED\n" : "NOT SAVED\n");
        std::fflush(stdout);
        app.exit(saved ? 0 : 1);
      }
    });
    return app.exec();
  }
  if (mode == "edit") {
    edit_to(8);
    const auto journal = journal_path(argv[3], window.sequence()->frame(0));
    auto* poll = new QTimer(&app);
    QObject::connect(poll, &QTimer::timeout, [journal, poll] {
      if (std::filesystem::exists(journal)) {
        std::printf("JOURNALED\n");
        std::fflush(stdout);
        poll->stop();
      }
    });
    poll->start(50);
    return app.exec();
  }
  if (mode == "save") {
    for (int n = 0;; ++n) {
      edit_to(n % 2 ? 6 : 8);
      if (!window.save_labels()) return 1;
      std::printf("SAVED %d\n", n);
      std::fflush(stdout);
    }
  }
  return 2;
}
