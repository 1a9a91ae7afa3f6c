// wildocc-studio: the GUI. `wildocc-studio [SEQ] [--scan N] [--screenshot OUT.png]`
#include <QApplication>
#include <QTimer>
#include <QCommandLineParser>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QJsonDocument>
#include <QJsonObject>
#include <array>
#include <cstdio>
#include <string_view>

#include "app/studio/main_window.h"
#include "core/formats/occupancy_io.h"
#include "core/rellis/layout.h"
#include "core/rellis/sequence.h"
#include "widgets/views/opengl_setup.h"
#include "app/studio/screenshot.h"
#include "core/common/process_clock.h"
#include "wildocc_version.h"

namespace {
// Every option of the studio, declared once for both the GUI and the
// display-less --help / --version path.
struct StudioOptions {
  QCommandLineOption scan{{"s", "scan"}, "scan index to show", "N", "0"};
  QCommandLineOption screenshot{"screenshot", "render the window to OUT.png and exit", "OUT.png"};
  QCommandLineOption labels{"labels", "folder of .npy grids to show (generate's, a dataset's OUT with one folder per sequence, or the published wildocc-v1 labels)", "DIR"};
  QCommandLineOption labels_format{"labels-format", "read labels folders as wildocc, wildocc-v1 or nuscenes (default: the folder's grid.yaml, else wildocc)", "FORMAT"};
  QCommandLineOption sequence{"sequence", "sequence of a dataset root to open first (default: the first)", "NAME"};
  QCommandLineOption calib_root{"calib-root", "also look for calibration in DIR/<seq>/ (repeatable)", "DIR"};
  QCommandLineOption layer{"layer", "voxel layer: truth, labels, difference, causes, visibility, edits (against the automatic grid), prediction, prediction-diff or none", "LAYER"};
  QCommandLineOption hide_unobserved{"hide-unobserved", "hide the voxels neither the LiDAR nor the camera saw (the scan's visibility masks)"};
  QCommandLineOption compare{"compare", "show the truth in a second view beside the first, cameras linked"};
  QCommandLineOption compare_labels{"compare-labels", "show this labels folder in the second view instead of the truth", "DIR"};
  QCommandLineOption window_layer{"window-layer", "show a layer of the pipeline's window: aggregate, ground, non-ground, scene (repeatable)", "NAME"};
  QCommandLineOption clip{"clip", "hide voxels outside the index box I0,J0,K0,I1,J1,K1 (inclusive)", "BOX"};
  QCommandLineOption coloring{"coloring", "colour points by class, intensity, height or scan (source scan)", "MODE"};
  QCommandLineOption predictions{"predictions", "a folder of OFFOcc predictions (wildocc infer --out) to overlay", "DIR"};
  QCommandLineOption user{"user", "the reviewer's name in the scans' verdicts (default: WILDOCC_USER, else the OS user)", "NAME"};
  QCommandLineOption review_sample{"review-sample", "step only through a spot-check sample of P % of the labels' scans "
                                                    "(wildocc review sample's, with --seed)", "P"};
  QCommandLineOption seed{"seed", "with --review-sample: the sample's seed", "S", "0"};

  void declare(QCommandLineParser& parser) const {
    parser.setApplicationDescription("WildOcc Studio: inspect RELLIS-3D sequences and their occupancy ground truth");
    parser.addHelpOption();
    parser.addVersionOption();
    parser.addPositionalArgument("INPUT", "sequence folder, or a dataset root (a folder of sequences), either [@split]; "
                                          "or a labels folder's manifest.json (opens its sequence with those labels)");
    parser.addOptions({scan, screenshot, labels, labels_format, sequence, calib_root, layer, hide_unobserved, compare, compare_labels,
                       window_layer, clip, coloring, predictions, user, review_sample, seed});
  }
};

void name_application() {
  QCoreApplication::setOrganizationName("WildOcc");
  QCoreApplication::setApplicationName("WildOcc Studio");
  QCoreApplication::setApplicationVersion(WILDOCC_VERSION_LINE);
}

// --help and --version print and exit without a display: Qt's GUI
// application would abort in the platform plugin first.
bool asks_for_help_or_version(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    if (a == "-h" || a == "--help" || a == "-?" || a == "--help-all" || a == "-v" || a == "--version") return true;
  }
  return false;
}
// A labels folder's manifest.json (a double-click in a file manager, the
// desktop entry's %f): the sequence it was generated from, and the folder as
// its labels. Empty sequence with `error` set when the file is not one.
struct ManifestInput {
  QString sequence, labels, error;
};
ManifestInput read_manifest_input(const QString& file) {
  ManifestInput in;
  QFile f(file);
  if (!f.open(QIODevice::ReadOnly)) {
    in.error = QString("%1: cannot read").arg(file);
    return in;
  }
  QJsonParseError parse{};
  const QJsonObject manifest = QJsonDocument::fromJson(f.readAll(), &parse).object();
  if (parse.error != QJsonParseError::NoError || !manifest.value("tool").toString().startsWith("wildocc generate")) {
    in.error = QString("%1: not the manifest of a labels folder written by wildocc generate").arg(file);
    return in;
  }
  const QString sequence = manifest.value("sequence").toString();
  if (sequence.isEmpty()) {
    in.error = QString("%1: names no sequence (a dataset run's manifest: open the dataset root with --labels)").arg(file);
    return in;
  }
  const QDir folder = QFileInfo(file).absoluteDir();
  in.sequence = sequence;
  // A relative path is as generate was given it: from where it ran, which is
  // not known; tried from here, from the labels folder and from beside it.
  if (QDir::isRelativePath(sequence)) {
    QDir beside = folder;
    beside.cdUp();
    for (const QString& candidate : {QDir::current().absoluteFilePath(sequence), folder.absoluteFilePath(sequence),
                                     beside.absoluteFilePath(sequence)})
      if (QFileInfo(candidate).isDir()) {
        in.sequence = candidate;
        break;
      }
  }
  in.labels = folder.absolutePath();
  return in;
}

}  // namespace

int main(int argc, char** argv) {
  wildocc::report_startup_moment("main entered");
  const StudioOptions options;
  if (asks_for_help_or_version(argc, argv)) {
    QCoreApplication app(argc, argv);
    name_application();
    QCommandLineParser parser;
    options.declare(parser);
    parser.process(app);  // prints and exits
    return 0;
  }
  wildocc::configure_opengl_surface();
  QApplication app(argc, argv);
  name_application();
  QCommandLineParser parser;
  options.declare(parser);
  parser.process(app);
  const auto& [scan, screenshot, labels, labels_format, sequence, calib_root, layer, hide_unobserved, compare, compare_labels,
               window_layer, clip, coloring, predictions, user, review_sample, seed] = options;

  wildocc::report_startup_moment("application made");
  wildocc::MainWindow window;
  wildocc::report_startup_moment("window made");
  if (parser.isSet(user)) window.set_review_user(parser.value(user));
  const QStringList args = parser.positionalArguments();
  const bool batch = parser.isSet(screenshot);
  if (parser.isSet(labels_format)) {
    try {
      window.set_labels_format(wildocc::parse_format(parser.value(labels_format).toStdString()));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "error: --labels-format: %s\n", e.what());
      return 1;
    }
  }
  std::vector<std::filesystem::path> calib_roots;
  for (const QString& dir : parser.values(calib_root)) calib_roots.emplace_back(dir.toStdString());
  window.set_calibration_roots(calib_roots);
  QString input = args.isEmpty() ? QString() : args.front(), manifest_labels;
  if (QFileInfo(input).isFile() && QFileInfo(input).fileName() == "manifest.json") {
    const ManifestInput from = read_manifest_input(input);
    if (!from.error.isEmpty()) {
      std::fprintf(stderr, "error: %s\n", qPrintable(from.error));
      return 1;
    }
    input = from.sequence;
    manifest_labels = from.labels;
  }
  if (!input.isEmpty()) {
    wildocc::report_startup_moment("opening the sequence");
    if (auto error = window.open_sequence(input, !batch, parser.value(sequence))) {
      std::fprintf(stderr, "error: %s\n", qPrintable(*error));
      if (batch) return 1;
    }
    if (parser.isSet(scan) || window.dataset_sequences().isEmpty()) window.show_scan(parser.value(scan).toInt());
    const QString labels_folder = parser.isSet(labels) ? parser.value(labels) : manifest_labels;
    if (!labels_folder.isEmpty())
      if (auto error = window.open_labels(labels_folder, !batch)) {
        std::fprintf(stderr, "error: %s\n", qPrintable(*error));
        if (batch) return 1;
      }
    const QString chosen = parser.value(layer);
    if (chosen == "truth") window.set_voxel_source(wildocc::VoxelSource::Truth);
    if (chosen == "labels") window.set_voxel_source(wildocc::VoxelSource::Labels);
    if (chosen == "difference") window.set_voxel_source(wildocc::VoxelSource::Difference);
    if (chosen == "causes") window.set_voxel_source(wildocc::VoxelSource::Causes);
    if (chosen == "visibility") window.set_voxel_source(wildocc::VoxelSource::Visibility);
    if (chosen == "none") window.set_voxel_source(wildocc::VoxelSource::None);
    if (chosen == "edits") window.set_voxel_source(wildocc::VoxelSource::Edits);
    if (parser.isSet(predictions)) {
      // `wildocc infer` output: every shown scan's prediction, against the ground truth.
      if (auto error = window.set_predictions_folder(parser.value(predictions))) {
        std::fprintf(stderr, "error: %s\n", qPrintable(*error));
        if (batch) return 1;
      } else if (!parser.isSet(layer)) {
        window.set_voxel_source(
            wildocc::VoxelSource::PredictionDiff);  // what --predictions is for, unless --layer says
      }
    }
    if (chosen == "prediction") window.set_voxel_source(wildocc::VoxelSource::Prediction);
    if (chosen == "prediction-diff") window.set_voxel_source(wildocc::VoxelSource::PredictionDiff);
    if (parser.isSet(review_sample)) {
      bool ok = false;
      const double percent = parser.value(review_sample).toDouble(&ok);
      const qulonglong s = parser.value(seed).toULongLong(&ok ? &ok : nullptr);
      if (!ok || !(percent > 0 && percent <= 100)) {
        std::fprintf(stderr, "error: --review-sample %s --seed %s: expected a percent in (0, 100] and a whole seed\n",
                     qPrintable(parser.value(review_sample)), qPrintable(parser.value(seed)));
        return 1;
      }
      if (!window.set_review_sample(percent, s) && batch) return 1;
    }
    if (parser.isSet(hide_unobserved)) window.set_hide_unobserved(true);
    if (parser.isSet(compare)) window.set_compare(true);
    if (parser.isSet(compare_labels))
      if (auto error = window.open_compare_labels(parser.value(compare_labels), !batch)) {
        std::fprintf(stderr, "error: %s\n", qPrintable(*error));
        if (batch) return 1;
      }
    const QStringList names{"aggregate", "ground", "non-ground", "scene"};
    for (const QString& name : parser.values(window_layer)) {
      if (!names.contains(name)) {
        std::fprintf(stderr, "error: --window-layer %s: expected aggregate, ground, non-ground or scene\n", qPrintable(name));
        return 1;
      }
      window.set_window_layer(static_cast<int>(names.indexOf(name)), true);
    }
    if (parser.isSet(clip)) {
      const QStringList parts = parser.value(clip).split(',');
      std::array<int, 6> v{};
      bool ok = parts.size() == 6;
      for (int n = 0; ok && n < 6; ++n) v[static_cast<size_t>(n)] = parts[n].toInt(&ok);
      if (!ok) {
        std::fprintf(stderr, "error: --clip %s: expected six integers I0,J0,K0,I1,J1,K1\n", qPrintable(parser.value(clip)));
        return 1;
      }
      window.set_clip_box(std::pair{wildocc::VoxelIndex{v[0], v[1], v[2]}, wildocc::VoxelIndex{v[3], v[4], v[5]}});
    }
    const QStringList modes{"class", "intensity", "height", "scan"};
    if (parser.isSet(coloring)) {
      if (!modes.contains(parser.value(coloring))) {
        std::fprintf(stderr, "error: --coloring %s: expected class, intensity, height or scan\n", qPrintable(parser.value(coloring)));
        return 1;
      }
      window.set_coloring(static_cast<wildocc::CloudColoring>(modes.indexOf(parser.value(coloring))));
    }
  }
  if (batch) return wildocc::write_screenshot(window, parser.value(screenshot)) ? 0 : 2;
  wildocc::report_startup_moment("files opened");
  window.restore_settings();
  window.show();
  wildocc::report_startup_moment("shown");
  QTimer::singleShot(0, [] { wildocc::report_startup_moment("event loop running"); });
  return app.exec();
}
