#include "core/common/system_names.h"

#include <unistd.h>

namespace wildocc {

std::string utc_iso8601(std::time_t when) {
  std::tm utc{};
  gmtime_r(&when, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

std::string utc_iso8601_now() { return utc_iso8601(std::time(nullptr)); }

std::string this_host_name() {
  char name[256] = {};
  if (::gethostname(name, sizeof name - 1) != 0) return "unknown host";
  return name;
}

}  // namespace wildocc
