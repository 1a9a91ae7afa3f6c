#pragma once
// Each subcommand of the `wildocc` CLI registers itself on the app; the work
// itself lives in wildocc_core.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <optional>

namespace wildocc {
class GridSpec;
class Ontology;

namespace cli {
void add_synth(CLI::App& app);
void add_info(CLI::App& app);
void add_convert(CLI::App& app);
void add_generate(CLI::App& app, int argc, char** argv);  // argv: the command line a part records
void add_eval(CLI::App& app);
void add_bench(CLI::App& app);
void add_review(CLI::App& app);  // sample, report, checkout, merge
void add_prelabel(CLI::App& app);
void add_offocc(CLI::App& app);  // train, infer, baseline

// --grid paper|wildocc-v1|wildocc-v2|FILE (YAML), default paper; shared by subcommands.
GridSpec grid_from(const std::optional<std::string>& grid);
inline constexpr const char* kGridHelp = "grid: paper (default), wildocc-v1, wildocc-v2 or a grid YAML file";
// --ontology FILE or the built-in one. The returned reference lives for the run.
const Ontology& ontology_from(const std::optional<std::filesystem::path>& ontology_file);
// The folder of the running executable, where its helpers are built (wildocc-offocc, wildocc-plot).
std::filesystem::path this_executable_folder();
// --plot: the wildocc-plot helper beside this executable draws `kind` (eval,
// stages) from `json` into `png` (written atomically); Qt stays out of the CLI.
void write_plot(const std::string& kind, const std::string& json, const std::filesystem::path& png, const std::string& title = {});
}  // namespace cli
}  // namespace wildocc
