#include "core/rellis/jpeg_size.h"

#include <fstream>

namespace wildocc {

std::optional<std::pair<int, int>> jpeg_size(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  auto byte = [&]() -> int { return in.get(); };
  if (byte() != 0xFF || byte() != 0xD8) return std::nullopt;  // SOI
  while (in) {
    int marker = byte();
    if (marker != 0xFF) return std::nullopt;
    while ((marker = byte()) == 0xFF) {}  // fill bytes
    if (marker == 0xD9 || marker == 0xDA || marker < 0) return std::nullopt;  // EOI / SOS before a frame header
    const int length = (byte() << 8) | byte();
    if (length < 2) return std::nullopt;
    const bool frame_header = marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
    if (frame_header) {
      byte();  // precision
      const int height = (byte() << 8) | byte();
      const int width = (byte() << 8) | byte();
      if (!in || width <= 0 || height <= 0) return std::nullopt;
      return std::make_pair(width, height);
    }
    in.seekg(length - 2, std::ios::cur);
  }
  return std::nullopt;
}

}  // namespace wildocc
