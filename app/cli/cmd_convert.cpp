#include <cstdio>

#include "app/cli/commands.h"
#include "core/common/error.h"
#include "core/common/progress.h"
#include "core/formats/occupancy_convert.h"
#include "core/grid/grid_spec.h"
#include "core/ontology/ontology.h"

namespace wildocc::cli {

namespace {
struct ConvertOptions {
  std::filesystem::path input, output;
  std::optional<std::string> from, to;
  std::optional<std::string> grid, to_grid;
  std::optional<std::filesystem::path> ontology;
  int occ3d_free = 17;
  bool quiet = false;
};

void run(const ConvertOptions& o) {
  OccupancyConversion conversion;
  if (o.grid) conversion.grid = grid_from(o.grid);  // else a folder's grid.yaml, else paper
  if (o.to_grid) conversion.to_grid = grid_from(o.to_grid);
  conversion.options.occ3d_free_label = o.occ3d_free;
  if (o.from) conversion.from = parse_format(*o.from);
  if (o.to) conversion.to = parse_format(*o.to);
  TerminalProgress progress(!o.quiet);
  const size_t files = convert_occupancy(o.input, o.output, conversion, ontology_from(o.ontology), progress);
  std::printf("converted %zu grid%s to %s\n", files, files == 1 ? "" : "s", o.output.c_str());
}
}  // namespace

void add_convert(CLI::App& app) {
  auto o = std::make_shared<ConvertOptions>();
  auto* cmd = app.add_subcommand("convert", "Convert occupancy grids between WildOcc, the published WildOcc labels (wildocc-v1), nuScenes-Occupancy, SemanticKITTI, Occ3D, PLY and PCD");
  cmd->add_option("IN", o->input, "grid file, or a folder of them")->required();
  cmd->add_option("OUT", o->output, "grid file, or a folder when IN is one")->required();
  const auto formats = CLI::IsMember(format_names());
  cmd->add_option("--from", o->from, "input format (default: the folder's grid.yaml, else the extension; .npy is wildocc)")->check(formats);
  cmd->add_option("--to", o->to, "output format (default: from the extension)")->check(formats);
  cmd->add_option("--grid", o->grid,
                  "the input's grid: paper (default), wildocc-v1, wildocc-v2 or a grid YAML file; a folder is read on "
                  "the grid its grid.yaml records, and a --grid naming another is refused");
  cmd->add_option("--to-grid", o->to_grid,
                  "the grid written (default: the input's): the voxels are moved into it when the grids are aligned, "
                  "refused otherwise");
  cmd->add_option("--ontology", o->ontology, "ontology YAML (default: built-in RELLIS-3D)")->check(CLI::ExistingFile);
  cmd->add_option("--occ3d-free", o->occ3d_free, "label Occ3D files use for free voxels")->capture_default_str();
  cmd->add_flag("-q,--quiet", o->quiet, "no progress bar");
  cmd->callback([o] { run(*o); });
}

}  // namespace wildocc::cli
