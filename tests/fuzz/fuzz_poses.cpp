// read_poses (core/rellis/poses.h): poses.txt, 12 numbers a line.
#include <cmath>

#include "core/rellis/poses.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace wildocc;
  const auto file = fuzz::write_input("poses.txt", data, size);
  fuzz::refusal_is_fine([&] {
    const Poses poses = read_poses(file);
    for (const auto& pose : poses)
      if (!pose.matrix().allFinite()) __builtin_trap();  // "exactly 12 finite numbers"
    (void)trajectory_length(poses);
  });
  return 0;
}
