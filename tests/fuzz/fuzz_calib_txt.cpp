// read_kitti_calib (core/rellis/calibration.h): KITTI calib.txt (P0..P3, Tr).
#include "core/rellis/calibration.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace wildocc;
  const auto file = fuzz::write_input("calib.txt", data, size);
  fuzz::refusal_is_fine([&] { (void)read_kitti_calib(file); });
  return 0;
}
