// read_transform_yaml (core/rellis/calibration.h) on transforms.yaml, the
// camera → LiDAR extrinsics under key os1_cloud_node-pylon_camera_node.
#include "core/rellis/calibration.h"
#include "core/rellis/layout.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace wildocc;
  const auto file = fuzz::write_input("transforms.yaml", data, size);
  fuzz::refusal_is_fine([&] {
    const Eigen::Isometry3d t = read_transform_yaml(file, layout::kCameraTransformKey);
    (void)t.inverse();
  });
  return 0;
}
