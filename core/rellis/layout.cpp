#include "core/rellis/layout.h"

#include <cmath>
#include <cstdio>

namespace wildocc::layout {

std::string frame_name(uint32_t frame) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%06u", frame);
  return buf;
}

std::string image_name(uint32_t frame, double stamp_seconds) {
  const auto seconds = static_cast<long long>(std::floor(stamp_seconds));
  const int millis = static_cast<int>(std::lround((stamp_seconds - static_cast<double>(seconds)) * 1000.0)) % 1000;
  char buf[64];
  std::snprintf(buf, sizeof buf, "frame%06u-%lld_%03d.jpg", frame, seconds, millis);
  return buf;
}

}  // namespace wildocc::layout
