#pragma once
// The names a file written for other people carries of when and where:
// UTC times as ISO 8601 ("2026-12-24T09:40:00Z": they sort as text), and
// this machine's host name. One spelling for the locks, the review file and
// the merge records.
#include <ctime>
#include <string>

namespace wildocc {

std::string utc_iso8601(std::time_t when);
std::string utc_iso8601_now();
// gethostname(), or "unknown host".
std::string this_host_name();

}  // namespace wildocc
