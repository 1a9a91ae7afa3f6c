// read_camera_info (core/rellis/calibration.h): the input as camera_info.txt,
// then as camera_distortion.txt beside a valid camera_info.txt. An accepted
// camera is then used the way projection.cpp uses it.
#include <Eigen/Core>

#include "core/rellis/calibration.h"
#include "tests/fuzz/fuzz_support.h"

namespace {
void use(const wildocc::CameraModel& camera) {
  (void)camera.project(Eigen::Vector3d(0.3, -0.2, 5.0));
  (void)camera.ray(camera.cx + 10.0, camera.cy - 7.0);
  (void)camera.scaled_to(480, 300);
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace wildocc;
  namespace fs = std::filesystem;
  static const fs::path valid = [] {
    const fs::path dir = fuzz::fresh_dir("camera-valid");
    write_camera_info(dir / "camera_info.txt", {}, CameraModel::rellis());
    return dir / "camera_info.txt";
  }();
  const auto file = fuzz::write_input("camera_info.txt", data, size);
  fuzz::refusal_is_fine([&] { use(read_camera_info(file, std::nullopt)); });
  fuzz::refusal_is_fine([&] { use(read_camera_info(valid, file)); });
  return 0;
}
