#pragma once
// Atomic writes of user data: write a temporary file in the target's folder,
// flush it to disk, then rename it over the target. A crash at any moment
// leaves either the old file or the new one, never a torn one.
#include <filesystem>
#include <functional>
#include <string_view>

namespace wildocc {

void write_file_atomically(const std::filesystem::path& target, std::string_view bytes);

// For libraries that insist on writing to a path themselves: `write_to` gets a
// temporary path in the target's folder and must create that file.
void write_file_atomically(const std::filesystem::path& target,
                           const std::function<void(const std::filesystem::path& temporary)>& write_to);

// Reads a whole file; throws DataError if it cannot be opened.
std::string read_file(const std::filesystem::path& file);

}  // namespace wildocc
