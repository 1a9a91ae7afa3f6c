#pragma once
// How a sequence is cut into windows, once for every reader and writer
// (generate, its shards and --plan, the studio's window of a scan, the
// intermediate folders): consecutive blocks of `window` scans, except that a
// remainder shorter than half a window joins the block before it. With
// RELLIS-3D's sequence lengths and 400-scan windows the last blocks used to
// hold 47, 319, 147, 184 and 59 scans: a 47-scan window is built from far
// fewer scans than configured, at an accuracy never measured. So a window
// holds between half a window and one and a half (a sequence shorter than a
// window is one window).
#include <cstddef>
#include <utility>
#include <vector>

namespace wildocc {

struct WindowBlock {
  size_t first = 0, last = 0;  // [first, last)
};

// Every block of a sequence of `scans` scans, in order; none when it has no scans.
std::vector<WindowBlock> window_blocks(size_t scans, size_t window);
// The block holding `scan` (scan < scans).
WindowBlock window_block_of(size_t scans, size_t window, size_t scan);

}  // namespace wildocc
