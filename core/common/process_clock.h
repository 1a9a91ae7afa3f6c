#pragma once
// How long this process has run, from the kernel's record of its start
// (/proc/self/stat), so that start-up figures include the dynamic loader's
// and the static initialisers' time before main.
namespace wildocc {

// Seconds since the process started (10 ms resolution: clock ticks); 0 when
// /proc cannot say.
double seconds_since_process_start();

// With WILDOCC_STARTUP_TIMES set, one line on stderr: "startup: MOMENT T s
// after the process started" (docs/studio.md, Start-up); else nothing.
void report_startup_moment(const char* moment);

}  // namespace wildocc
