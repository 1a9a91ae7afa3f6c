// A studio that a test kills: `studio_edit_child edit SEQ LABELS` makes an
// edit through the real window and its journal timer, prints JOURNALED when
// the journal is on disk, and runs on; `studio_edit_child save SEQ LABELS`
// saves two alternating edits of scan 0 over and over, printing SAVED n.
#include <QApplication>
#include <QTimer>
#include <cstdio>
#include <filesystem>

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
  if (argc != 4) {
    std::fprintf(stderr, "usage: studio_edit_child edit|save SEQ LABELS\n");
    return 2;
  }
  const std::string mode = argv[1];
  MainWindow window;
  if (window.open_sequence(argv[2], false) || window.open_labels(argv[3], false)) return 1;
  LabelEditor& editor = window.editor();
  const GridSpec spec = GridSpec::paper_default();
  // Scan 0, every occupied voxel in the nearer half: relabelled to "other", or back.
  const auto box = select_box(spec, {0, 0, 0}, {49, 99, 39});
  const auto edit_to = [&](uint8_t label) {
    editor.apply({{0, make_label_edit(editor.grid(0), box, label, {}, true)}}, "child edit");
  };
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
