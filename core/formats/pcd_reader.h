#pragma once
// A PCD reader of our own (ASCII, binary and binary_compressed, PCD v0.7 as
// PCL writes it): every count in the header is checked against the bytes
// that are there before anything is allocated. PCL's PCDReader, used before,
// dereferenced null on a header-only file (finding F3), threw
// std::length_error from its body parser (F7) and, uninstrumented, left a
// heap corruption that ASan reported 3 606 inputs later (docs/reliability.md).
// LZF is liblzf's lzf_decompress (PCL's own is a copy of it), which
// bounds-checks both buffers.
#include <filesystem>

#include "core/formats/point_table.h"

namespace wildocc {

// Throws DataError naming the file and the first thing wrong.
PointTable read_pcd(const std::filesystem::path& file);

}  // namespace wildocc
