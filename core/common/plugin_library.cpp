#include "core/common/plugin_library.h"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <vector>

#include "core/common/error.h"

namespace wildocc {
namespace fs = std::filesystem;

namespace {

// Where the object holding this code (the executable, or the Python
// extension) lies.
fs::path this_object() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&plugin_search_path), &info) == 0 || !info.dli_fname) return {};
  std::error_code ec;
  const fs::path file = fs::weakly_canonical(info.dli_fname, ec);
  return ec ? fs::path(info.dli_fname) : file;
}

bool lies_under(const fs::path& file, const fs::path& folder) {
  const auto [end, _] = std::mismatch(folder.begin(), folder.end(), file.begin(), file.end());
  return !folder.empty() && end == folder.end();
}

// An installation's plugins lie in <prefix>/<libdir>/wildocc, and the
// program in <prefix>/bin (the CLI, the studio) or deeper (the Python module
// in <prefix>/lib/python3/dist-packages/wildocc): the nearest folder of an
// ancestor that has one is that installation's. The prefix the build was
// configured with comes last (a package's prefix may differ from it:
// /usr against /usr/local).
std::vector<fs::path> installed_folders(const fs::path& object) {
  std::vector<fs::path> folders;
  for (fs::path up = object.parent_path(); !up.empty(); up = up.parent_path()) {
    const fs::path candidate = up / WILDOCC_INSTALL_LIBDIR / "wildocc";
    std::error_code ec;
    if (fs::is_directory(candidate, ec)) {
      folders.push_back(candidate);
      break;
    }
    if (up == up.root_path()) break;
  }
  if (folders.empty() || folders.front() != fs::path(WILDOCC_INSTALL_PLUGIN_DIR)) folders.emplace_back(WILDOCC_INSTALL_PLUGIN_DIR);
  return folders;
}

std::vector<fs::path> search_folders() {
  std::vector<fs::path> folders;
  if (const char* dir = std::getenv("WILDOCC_PLUGIN_DIR"); dir && *dir) folders.emplace_back(dir);
  std::error_code ec;
  const fs::path build = fs::weakly_canonical(WILDOCC_BUILD_DIR, ec);
  const fs::path object = this_object();
  if (!ec && lies_under(object, build)) {
    folders.emplace_back(WILDOCC_BUILD_PLUGIN_DIR);
  } else {
    for (fs::path& folder : installed_folders(object)) folders.push_back(std::move(folder));
  }
  return folders;
}

}  // namespace

std::string plugin_search_path() {
  std::string path;
  for (const fs::path& folder : search_folders()) path += (path.empty() ? "" : ":") + folder.string();
  return path;
}

void* plugin_symbol(const std::string& file, const char* symbol, const char* package) {
  static std::mutex loading;
  const std::lock_guard<std::mutex> one_at_a_time(loading);
  std::string reasons;
  for (const fs::path& folder : search_folders()) {
    const fs::path candidate = folder / file;
    if (!fs::exists(candidate)) {
      reasons += "\n  " + candidate.string() + ": not there";
      continue;
    }
    // RTLD_NODELETE: the plugin's code stays mapped for the program's life
    // (its statics are destroyed at exit, not at a dlclose of ours).
    void* library = dlopen(candidate.c_str(), RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
    if (!library) {
      reasons += "\n  " + candidate.string() + ": " + dlerror();
      continue;
    }
    if (void* address = dlsym(library, symbol)) return address;
    reasons += "\n  " + candidate.string() + ": no " + symbol;
  }
  throw Error("cannot load " + file + ", the engine this needs (install the " + package + " package, or build the project):" + reasons);
}

}  // namespace wildocc
