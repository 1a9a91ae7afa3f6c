// The scaffolding of both CLI executables (wildocc, wildocc-offocc): the
// global --threads budget, parsing, and one "error: ..." line for a failure.
#include "app/cli/cli_app.h"

#include <cstdio>

#include "core/common/error.h"
#include "core/common/progress.h"
#include "core/common/thread_budget.h"
#include "wildocc_version.h"

namespace wildocc::cli {

int run_cli(int argc, char** argv, const std::function<void(CLI::App&)>& add_subcommands) {
  // Named "wildocc" in both executables: the helper's usage lines read as the user typed them.
  CLI::App app{"wildocc — build, inspect and convert 3D semantic occupancy ground truth of off-road scenes", "wildocc"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("wildocc ") + WILDOCC_VERSION_LINE);
  // One thread budget for every stage (core/common/thread_budget.h); given
  // before or after the subcommand's name (the subcommands fall through to it).
  int threads = 0;
  app.add_option("--threads", threads, "threads for every parallel stage (default: SLURM_CPUS_PER_TASK, else all cores)")
      ->check(CLI::Range(1, 4096));
  app.fallthrough();
  app.parse_complete_callback([&threads] { apply_thread_budget(resolve_thread_budget(threads)); });
  add_subcommands(app);
  install_interrupt_handler();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const Cancelled&) {
    std::fprintf(stderr, "\ncancelled\n");
    return 130;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace wildocc::cli
