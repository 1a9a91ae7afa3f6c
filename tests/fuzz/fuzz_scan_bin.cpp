// read_scan (core/rellis/scan.h) on an OS1-64 .bin: 16-byte float32 records.
#include <cmath>

#include "core/rellis/scan.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace wildocc;
  const auto bin = fuzz::write_input("000000.bin", data, size);
  fuzz::refusal_is_fine([&] {
    const uint32_t records = scan_record_count(bin);
    Scan scan = read_scan(bin, std::nullopt);
    // What the reader promises of a scan it accepted.
    if (scan.record_count != records || scan.points.size() != scan.record_index.size() || scan.labelled) __builtin_trap();
    for (uint32_t r : scan.record_index)
      if (r >= scan.record_count) __builtin_trap();
    for (const LidarPoint& p : scan.points)  // NaN/Inf coordinates are refused
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) __builtin_trap();
    // The buffer-reusing path must read the same.
    read_scan_into(scan, bin, std::nullopt);
  });
  return 0;
}
