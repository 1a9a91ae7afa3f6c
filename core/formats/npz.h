#pragma once
// NumPy .npz archives (a zip of .npy members), through libzip.
#include <filesystem>
#include <functional>
#include <map>
#include <string>

#include "core/formats/npy.h"

namespace wildocc {

// Member names without the ".npy" suffix, as numpy.load shows them.
// `wanted` (optional): only the members it accepts are decompressed.
std::map<std::string, NpyArray> read_npz(const std::filesystem::path& file,
                                         const std::function<bool(const std::string&)>& wanted = {});
// Deflate-compressed like numpy.savez_compressed; atomic.
void write_npz(const std::filesystem::path& file, const std::map<std::string, NpyArray>& arrays);

}  // namespace wildocc
