#pragma once
// Shared libraries of the project loaded when first needed rather than at
// start-up (dlopen), so that a program maps only the engines it uses: the
// Open3D Poisson plugin (core/pipeline/open3d_poisson/) is the one so far.
#include <string>

namespace wildocc {

// The folders searched for a plugin, in order: $WILDOCC_PLUGIN_DIR when set;
// the build tree's plugin folder when the code asking lives in that build
// tree (its tests, its CLI, its Python module); else the installed one:
// <prefix>/<libdir>/wildocc of the nearest ancestor folder of the program
// that has one (/usr/bin/wildocc: /usr/lib/wildocc), then the configured
// prefix's. Only the build that made a program serves it, so a
// build never loads an installed package's plugin of another version.
std::string plugin_search_path();

// `symbol` of plugin `file` (e.g. "libwildocc_open3d_poisson.so"), loading it
// once; throws Error naming the Debian package that ships it, the folders
// searched and dlopen's reason when it is not found or does not load.
void* plugin_symbol(const std::string& file, const char* symbol, const char* package);

}  // namespace wildocc
