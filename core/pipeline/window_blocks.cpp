#include "core/pipeline/window_blocks.h"

#include <algorithm>

namespace wildocc {

std::vector<WindowBlock> window_blocks(size_t scans, size_t window) {
  window = std::max<size_t>(window, 1);
  std::vector<WindowBlock> blocks;
  for (size_t first = 0; first < scans; first += window) blocks.push_back({first, std::min(scans, first + window)});
  // A short remainder (under half a window) is built with the block before it.
  if (blocks.size() > 1 && 2 * (blocks.back().last - blocks.back().first) < window) {
    blocks[blocks.size() - 2].last = scans;
    blocks.pop_back();
  }
  return blocks;
}

WindowBlock window_block_of(size_t scans, size_t window, size_t scan) {
  const std::vector<WindowBlock> blocks = window_blocks(scans, window);
  for (const WindowBlock& b : blocks)
    if (scan < b.last) return b;
  return blocks.empty() ? WindowBlock{} : blocks.back();
}

}  // namespace wildocc
