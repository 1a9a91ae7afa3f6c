// wildocc-render: a view of a scan rendered with no X server (Mesa through
// EGL or OSMesa, --gl),
// for headless servers and screenshot tests. Thin: loads data through core,
// draws through the widgets' scene layers.
//   wildocc-render SEQ --scan N --layer truth|labels|none [--labels DIR] [--gl egl|osmesa] --out OUT.png
#include "wildocc_version.h"
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>

#include "core/common/error.h"
#include "core/formats/labels_folder.h"
#include "core/formats/occupancy_io.h"
#include "core/rellis/dataset.h"
#include "core/ontology/ontology.h"
#include "core/rellis/layout.h"
#include "core/rellis/sequence.h"
#include "widgets/offscreen/offscreen_window.h"
#include "widgets/views/scene_layers.h"

using namespace wildocc;
namespace fs = std::filesystem;

namespace {
struct RenderOptions {
  std::string sequence;
  fs::path out = "render.png";
  std::optional<fs::path> labels;
  std::optional<std::string> labels_format, sequence_name;
  std::vector<fs::path> calib_roots;
  std::string layer = "truth", size = "1280x800";
  std::optional<std::string> gl;
  size_t scan = 0;
  bool no_points = false;
};

bool is_uniform(const std::vector<uint8_t>& rgb) {
  for (size_t i = 3; i < rgb.size(); i += 3)
    if (rgb[i] != rgb[0] || rgb[i + 1] != rgb[1] || rgb[i + 2] != rgb[2]) return false;
  return true;
}

int run(const RenderOptions& o) {
  int width = 0, height = 0;
  if (std::sscanf(o.size.c_str(), "%dx%d", &width, &height) != 2 || width <= 0 || height <= 0)
    throw wildocc::Error("--size must look like 1280x800");
  const DatasetSelection dataset = select_dataset(o.sequence, {o.calib_roots});
  size_t chosen = 0;
  if (o.sequence_name) {
    while (chosen < dataset.sequences.size() && dataset.sequences[chosen].name != *o.sequence_name) ++chosen;
    if (chosen == dataset.sequences.size()) throw wildocc::Error("--sequence " + *o.sequence_name + ": not in " + o.sequence);
  }
  const Sequence seq = dataset.open(chosen, Ontology::default_ontology());
  if (o.scan >= seq.size()) throw wildocc::Error("--scan " + std::to_string(o.scan) + ": the sequence has " + std::to_string(seq.size()) + " scans");
  const fs::path grid_yaml = seq.root() / "wildocc_truth" / "grid.yaml";
  const GridSpec spec = fs::exists(grid_yaml) ? GridSpec::from_yaml_file(grid_yaml) : GridSpec::paper_default();
  SceneLayers layers;
  layers.set_scan(seq.load_scan(o.scan), spec, seq.ontology());
  layers.set_points_visible(!o.no_points);
  std::optional<OccupancyGrid> grid;
  const std::string frame = layout::frame_name(seq.frame(o.scan));
  if (o.layer == "truth") grid = read_occupancy(seq.root() / "wildocc_truth" / (frame + ".npz"), OccupancyFormat::Occ3D, spec, seq.ontology());
  if (o.layer == "labels") {
    if (!o.labels) throw wildocc::Error("--layer labels needs --labels DIR");
    // A dataset's labels folder holds one folder per sequence.
    fs::path dir = *o.labels;
    if (!fs::exists(dir / kLabelsFolderFile) && fs::is_directory(dir / seq.name())) dir /= seq.name();
    const OccupancyFormat format = folder_format(dir, o.labels_format ? std::optional(parse_format(*o.labels_format)) : std::nullopt)
                                       .value_or(OccupancyFormat::WildOcc);
    grid = read_occupancy(dir / (frame + ".npy"), format, spec, seq.ontology());
  }
  layers.set_voxels(grid ? &*grid : nullptr, spec, occupancy_palette(seq.ontology()), VoxelFilter{});
  OffscreenWindow window(width, height, o.gl ? std::optional(parse_gl_backend(*o.gl)) : std::nullopt);
  window.add_renderer(layers.renderer());
  const auto rgb = window.render_rgb();
  if (is_uniform(rgb)) throw wildocc::Error("the render is uniform: the OpenGL context does not draw");
  write_png(o.out.string(), rgb, width, height);
  std::printf("wrote %s (%dx%d, %zu points, %zu voxel faces) with %s through %s\n", o.out.c_str(), width, height,
              layers.point_count(), layers.voxel_face_count(), OffscreenWindow::describe_gl().c_str(),
              gl_backend_name(window.backend()).c_str());
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"wildocc-render — render a scan's view with no X server (Mesa through EGL or OSMesa)"};
  RenderOptions o;
  app.set_version_flag("--version", std::string("wildocc-render ") + WILDOCC_VERSION_LINE);
  app.add_option("SEQ", o.sequence, "sequence folder, or a dataset root with --sequence")->required();
  app.add_option("--sequence", o.sequence_name, "sequence of a dataset root (default: its first)");
  app.add_option("--labels-format", o.labels_format, "format of the labels folder (default: its grid.yaml, else wildocc)")
      ->check(CLI::IsMember({"wildocc", "wildocc-v1", "nuscenes"}));
  app.add_option("--calib-root", o.calib_roots, "also look for calibration in DIR/<seq>/")->check(CLI::ExistingDirectory);
  app.add_option("--scan", o.scan, "scan index")->capture_default_str();
  app.add_option("--layer", o.layer, "voxel layer")->check(CLI::IsMember({"truth", "labels", "none"}))->capture_default_str();
  app.add_option("--labels", o.labels, "folder of .npy grids (generate's, or the published wildocc-v1 labels)")->check(CLI::ExistingDirectory);
  app.add_option("--out", o.out, "PNG to write")->capture_default_str();
  app.add_option("--size", o.size, "WIDTHxHEIGHT")->capture_default_str();
  app.add_flag("--no-points", o.no_points, "hide the scan's points");
  app.add_option("--gl", o.gl, "OpenGL context: egl (Mesa's surfaceless EGL) or osmesa (default: egl, else osmesa)")
      ->check(CLI::IsMember({"egl", "osmesa"}));
  try {
    app.parse(argc, argv);
    return run(o);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
