#pragma once
// Strict parsing of whitespace-separated numbers in small text files.
#include <filesystem>
#include <string_view>
#include <vector>

namespace wildocc {

// Every token must be a finite number; throws DataError naming `file` otherwise.
std::vector<double> parse_numbers(std::string_view text, const std::filesystem::path& file);

}  // namespace wildocc
