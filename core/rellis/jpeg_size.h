#pragma once
// Size of a JPEG image from its frame header, without decoding it (the
// sequence needs its camera's image size at open, which must stay fast).
#include <filesystem>
#include <optional>
#include <utility>

namespace wildocc {

// (width, height), or empty when the file is not a readable baseline or
// progressive JPEG.
std::optional<std::pair<int, int>> jpeg_size(const std::filesystem::path& file);

}  // namespace wildocc
