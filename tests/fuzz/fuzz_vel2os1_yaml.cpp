// read_transform_yaml (core/rellis/calibration.h) on vel2os1.yaml, the
// Velodyne → Ouster extrinsics under key vel2os1.
#include "core/rellis/calibration.h"
#include "core/rellis/layout.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace wildocc;
  const auto file = fuzz::write_input("vel2os1.yaml", data, size);
  fuzz::refusal_is_fine([&] {
    const Eigen::Isometry3d t = read_transform_yaml(file, layout::kVelodyneTransformKey);
    (void)t.inverse();
  });
  return 0;
}
