// wildocc-studio: the GUI. `wildocc-studio [SEQ] [--scan N] [--screenshot OUT.png]`
#include <QApplication>
#include <QCommandLineParser>
#include <cstdio>

#include "app/studio/main_window.h"
#include "widgets/views/opengl_setup.h"
#include "app/studio/screenshot.h"

int main(int argc, char** argv) {
  wildocc::configure_opengl_surface();
  QApplication app(argc, argv);
  QApplication::setOrganizationName("WildOcc");
  QApplication::setApplicationName("WildOcc Studio");
  QCommandLineParser parser;
  parser.setApplicationDescription("WildOcc Studio: inspect RELLIS-3D sequences and their occupancy ground truth");
  parser.addHelpOption();
  parser.addPositionalArgument("SEQ", "sequence folder to open");
  QCommandLineOption scan({"s", "scan"}, "scan index to show", "N", "0");
  QCommandLineOption screenshot("screenshot", "render the window to OUT.png and exit", "OUT.png");
  parser.addOptions({scan, screenshot});
  parser.process(app);

  wildocc::MainWindow window;
  const QStringList args = parser.positionalArguments();
  const bool batch = parser.isSet(screenshot);
  if (!args.isEmpty()) {
    if (auto error = window.open_sequence(args.front(), !batch)) {
      std::fprintf(stderr, "error: %s\n", qPrintable(*error));
      if (batch) return 1;
    }
    window.show_scan(parser.value(scan).toInt());
  }
  if (batch) return wildocc::write_screenshot(window, parser.value(screenshot)) ? 0 : 2;
  window.show();
  return app.exec();
}
