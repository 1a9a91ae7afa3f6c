#pragma once
// The scaffolding both CLI executables share (cli_app.cpp).
#include <CLI/CLI.hpp>
#include <functional>

namespace wildocc::cli {

// Parses argv with the subcommands `add_subcommands` registers and runs the
// chosen one; returns the process's exit status.
int run_cli(int argc, char** argv, const std::function<void(CLI::App&)>& add_subcommands);

}  // namespace wildocc::cli
