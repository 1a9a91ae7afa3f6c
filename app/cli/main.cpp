// wildocc: the command line of WildOcc Studio. Thin: parses options and calls
// core. The OFFOcc subcommands run in the wildocc-offocc helper beside this
// executable (offocc_commands.h), so no other subcommand loads LibTorch.
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>

#include "app/cli/cli_app.h"
#include "app/cli/commands.h"
#include "app/cli/offocc_commands.h"
#include "core/common/heap_policy.h"

namespace {
namespace fs = std::filesystem;

// The subcommand argv names: the first word that is neither an option nor
// the value of the one global option that takes one.
std::optional<std::string> subcommand_of(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--threads") {
      ++i;
      continue;
    }
    if (!arg.empty() && arg[0] == '-') continue;
    return arg;
  }
  return std::nullopt;
}

fs::path offocc_helper() { return wildocc::cli::this_executable_folder() / "wildocc-offocc"; }

// Replaces this process with the helper, same arguments; returns only when
// it cannot (a build without LibTorch has no helper).
int run_offocc_helper(int argc, char** argv) {
  const fs::path helper = offocc_helper();
  if (!fs::exists(helper)) {
    std::fprintf(stderr, "error: %s needs LibTorch: %s is not there (install the wildocc-offocc package, or libtorch-dev and rebuild)\n", argv[argc > 0 ? 1 : 0],
                 helper.c_str());
    return 1;
  }
  std::string program = helper.string();
  argv[0] = program.data();
  ::execv(program.c_str(), argv);
  std::fprintf(stderr, "error: cannot run %s: %s\n", program.c_str(), std::strerror(errno));
  return 1;
}

// Listed in `wildocc --help`; never run here (main hands them over first).
void add_offocc_listing(CLI::App& app) {
  for (const auto& c : wildocc::cli::kOffoccCommands) app.add_subcommand(c.name, c.description)->allow_extras();
}
}  // namespace

int main(int argc, char** argv) {
  // Scans read one after another allocate the same few hundred kB again and
  // again: kept in the heap instead of mapped and unmapped each time (eval of
  // 80 scans spent a fifth of its time in page faults).
  wildocc::keep_freed_memory_on_the_heap(size_t{64} << 20, size_t{256} << 20);
  if (const auto name = subcommand_of(argc, argv); name && wildocc::cli::is_offocc_command(name->c_str()))
    return run_offocc_helper(argc, argv);
  return wildocc::cli::run_cli(argc, argv, [&](CLI::App& app) {
    wildocc::cli::add_synth(app);
    wildocc::cli::add_info(app);
    wildocc::cli::add_convert(app);
    wildocc::cli::add_generate(app, argc, argv);
    wildocc::cli::add_eval(app);
    wildocc::cli::add_bench(app);
    wildocc::cli::add_review(app);
    wildocc::cli::add_prelabel(app);
    add_offocc_listing(app);
  });
}
