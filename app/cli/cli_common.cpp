// What the subcommands of both CLI executables share: --grid and --ontology,
// and the charts drawn by the wildocc-plot helper.
#include <spawn.h>
#include <sys/wait.h>

#include <cstring>
#include <vector>

#include "app/cli/commands.h"
#include "core/common/atomic_file.h"
#include "core/common/error.h"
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

std::filesystem::path this_executable_folder() {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path(".") : self.parent_path();
}

namespace {
// Beside this executable (the build tree), else in the package's
// libexec folder (/usr/libexec/wildocc: a helper, not a command of its own).
std::filesystem::path plot_helper() {
  const std::filesystem::path bin = this_executable_folder();
  const std::filesystem::path beside = bin / "wildocc-plot", installed = bin.parent_path() / "libexec/wildocc/wildocc-plot";
  return std::filesystem::exists(beside) || !std::filesystem::exists(installed) ? beside : installed;
}
}  // namespace

void write_plot(const std::string& kind, const std::string& json, const std::filesystem::path& png, const std::string& title) {
  const std::filesystem::path helper = plot_helper();
  if (!std::filesystem::exists(helper))
    throw Error("--plot needs " + helper.string() + " (built with the studio's Qt; in the wildocc package)");
  const std::filesystem::path input = png.string() + ".plot.json";  // beside the picture, gone afterwards
  write_file_atomically(input, json);
  std::vector<std::string> args{helper.string(), kind, input.string(), png.string(), title};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = ::posix_spawn(&pid, helper.c_str(), nullptr, nullptr, argv.data(), environ);
  int status = 0;
  if (spawned == 0) ::waitpid(pid, &status, 0);
  std::error_code ignored;
  std::filesystem::remove(input, ignored);
  if (spawned != 0) throw Error("cannot run " + helper.string() + ": " + std::strerror(spawned));
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) throw Error(helper.string() + " could not draw " + png.string());
}

}  // namespace wildocc::cli
