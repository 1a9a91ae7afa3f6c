// wildocc-plot: the CLI's pictures (issue 42), in a helper of their own so
// that `wildocc` itself never loads Qt (a subcommand loads only the engines
// it uses): `wildocc eval --plot` and `wildocc bench generate --plot` write
// their JSON and run it.
//   wildocc-plot eval EVAL.json OUT.png [TITLE]
//   wildocc-plot stages STAGES.json OUT.png
#include <QBuffer>
#include <QGuiApplication>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "app/plot/charts.h"
#include "core/common/atomic_file.h"
#include "core/ontology/ontology.h"

int main(int argc, char** argv) {
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");  // no display needed
  QGuiApplication app(argc, argv);
  const QStringList args = app.arguments();
  if (args.size() < 4 || (args[1] != "eval" && args[1] != "stages")) {
    std::fprintf(stderr, "usage: wildocc-plot eval EVAL.json OUT.png [TITLE] | stages STAGES.json OUT.png\n");
    return 2;
  }
  try {
    const nlohmann::json in = nlohmann::json::parse(wildocc::read_file(args[2].toStdString()));
    const QImage image = args[1] == "eval" ? wildocc::eval_chart(in, wildocc::Ontology::default_ontology(), args.value(4))
                                           : wildocc::stages_chart(in);
    QByteArray png;
    QBuffer buffer(&png);
    buffer.open(QIODevice::WriteOnly);
    if (!image.save(&buffer, "PNG")) throw std::runtime_error("cannot encode the PNG");
    wildocc::write_file_atomically(args[3].toStdString(), std::string_view(png.constData(), static_cast<size_t>(png.size())));
    std::printf("wrote %s (%dx%d)\n", qPrintable(args[3]), image.width(), image.height());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
