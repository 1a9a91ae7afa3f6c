// wildocc: the command line of WildOcc Studio. Thin: parses options and calls core.
#include <cstdio>

#include "app/cli/commands.h"
#include "core/common/error.h"
#include "core/common/progress.h"
#include "core/common/thread_budget.h"
#include "core/grid/grid_spec.h"
#include "core/ontology/ontology.h"

namespace wildocc::cli {

GridSpec grid_from(const std::optional<std::string>& grid) {
  return grid ? GridSpec::from_name_or_file(*grid) : GridSpec::paper_default();
}

const Ontology& ontology_from(const std::optional<std::filesystem::path>& ontology_file) {
  static std::optional<Ontology> loaded;
  if (!ontology_file) return Ontology::default_ontology();
  loaded = Ontology::load(*ontology_file);
  return *loaded;
}

}  // namespace wildocc::cli

int main(int argc, char** argv) {
  CLI::App app{"wildocc — build, inspect and convert 3D semantic occupancy ground truth of off-road scenes"};
  app.require_subcommand(1);
  // One thread budget for every stage (core/common/thread_budget.h); given
  // before or after the subcommand's name (the subcommands fall through to it).
  int threads = 0;
  app.add_option("--threads", threads, "threads for every parallel stage (default: SLURM_CPUS_PER_TASK, else all cores)")
      ->check(CLI::Range(1, 4096));
  app.fallthrough();
  app.parse_complete_callback([&threads] { wildocc::apply_thread_budget(wildocc::resolve_thread_budget(threads)); });
  wildocc::cli::add_synth(app);
  wildocc::cli::add_info(app);
  wildocc::cli::add_convert(app);
  wildocc::cli::add_generate(app, argc, argv);
  wildocc::cli::add_eval(app);
  wildocc::cli::add_bench(app);
  wildocc::cli::add_offocc(app);
  wildocc::install_interrupt_handler();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const wildocc::Cancelled&) {
    std::fprintf(stderr, "\ncancelled\n");
    return 130;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
