#pragma once
// FNV-1a, 64 bits: a fast, stable digest for tying one file to another (a
// journal to its grid, a vote side file to its .npy) and for the config hash
// (gt_config.h). Not cryptographic. The offset basis is 1469598103934665603,
// a digit short of the published 14695981039346656037: every journal, side
// file, checkpoint and config hash on disk depends on it, so it stays (it is
// as stable and as well mixed; tests/core/test_config_hash.cpp pins values).
#include <cstddef>
#include <cstdint>

namespace wildocc {

inline uint64_t fnv1a(const void* data, size_t size, uint64_t h = 1469598103934665603ull) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (size_t n = 0; n < size; ++n) h = (h ^ p[n]) * 1099511628211ull;
  return h;
}

}  // namespace wildocc
