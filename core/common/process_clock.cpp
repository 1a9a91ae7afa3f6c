#include "core/common/process_clock.h"

#include <time.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace wildocc {

double seconds_since_process_start() {
  std::ifstream stat("/proc/self/stat");
  std::string line;
  if (!std::getline(stat, line)) return 0;
  // Field 2, the command, is in parentheses and may hold spaces: count from its end.
  const size_t close = line.rfind(')');
  if (close == std::string::npos) return 0;
  std::istringstream fields(line.substr(close + 2));
  std::string field;
  for (int n = 3; n < 22 && fields >> field; ++n) {
  }
  unsigned long long start_ticks = 0;
  if (!(fields >> start_ticks)) return 0;
  timespec now{};
  if (clock_gettime(CLOCK_BOOTTIME, &now) != 0) return 0;
  const double boot_seconds = static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
  return boot_seconds - static_cast<double>(start_ticks) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

void report_startup_moment(const char* moment) {
  static const bool report = std::getenv("WILDOCC_STARTUP_TIMES") != nullptr;
  if (report) std::fprintf(stderr, "startup: %s %.3f s after the process started\n", moment, seconds_since_process_start());
}

}  // namespace wildocc
