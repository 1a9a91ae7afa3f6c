#!/usr/bin/env bash
# Builds WildOcc Studio with clang-14, AddressSanitizer + UndefinedBehaviorSanitizer
# (and the libFuzzer harnesses) in build-asan/, and runs CTest there
# (docs/reliability.md):
#   packaging/run-asan-tests.sh ci     what CI affords: the fast core tests and the fuzz smoke
#                                      tests of the 22 harnesses without LibTorch, GUI off
#   packaging/run-asan-tests.sh core   every core + CLI test and every fuzz smoke test, GUI off
#   packaging/run-asan-tests.sh all    every test, GUI tests under packaging/with-display.sh
# Any sanitizer report fails its test. Extra arguments go to ctest
# (e.g. -R test_editing). WILDOCC_JOBS sets build and test parallelism (2).
set -euo pipefail
top=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
mode=${1:-core}
[ $# -gt 0 ] && shift
# CI's share (docs/reliability.md, "Sanitizers"): the slow core and CLI tests
# (pipeline, CLI, synth, dataset, release, OFFOcc) take 1,900 s under ASan on
# 2 cores, more than CI's budget; they run with `core`.
ci_tests='^(test_ontology|test_rellis_io|test_occupancy_formats|test_cloud_io|test_grid_diff|test_editing|test_edit_safety|test_config_hash|test_voxel_geometry|test_reliability|fuzz_.*)$'
ci_targets="test_ontology test_rellis_io test_occupancy_formats test_cloud_io test_grid_diff test_editing test_edit_safety test_config_hash test_voxel_geometry test_reliability"
case "$mode" in
  ci) preset=asan-core ;;
  core) preset=asan-core ;;
  all) preset=asan ;;
  *) echo "usage: packaging/run-asan-tests.sh [ci|core|all] [ctest arguments...]" >&2; exit 2 ;;
esac
jobs=${WILDOCC_JOBS:-2}
command -v clang++-14 >/dev/null || { echo "run-asan-tests: clang++-14 missing (apt-get install clang-14 libclang-rt-14-dev)" >&2; exit 2; }

cd "$top"
start=$(date +%s)
# Both presets share build-asan/: `all` after `core` only adds the GUI targets.
cmake --preset "$preset"
if [ "$mode" = ci ]; then
  harnesses=$(sed -n 's/^  \(fuzz_[a-z_0-9 ]*\).*/\1/p' tests/fuzz/CMakeLists.txt | tr '\n' ' ')
  cmake --build build-asan -- -j"$jobs" $ci_targets $harnesses
else
  cmake --build --preset "$preset" -- -j"$jobs"
fi
built=$(date +%s)

# Stop at the first report, with its stack; a report is a failed test.
# LeakSanitizer skips only the third-party leaks of packaging/lsan.supp (each explained there).
export ASAN_OPTIONS="halt_on_error=1:abort_on_error=1:print_stacktrace=1:detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1:strict_init_order=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:report_error_type=1"
export LSAN_OPTIONS="suppressions=$top/packaging/lsan.supp:print_suppressions=0"
# Sanitized code runs 2-5x slower: QtTest's 5-minute limit per test function
# (which aborts the test, looking like a crash) becomes an hour.
# CTest's guard per test is an hour: under load test_cli and test_offocc
# passed CTest's former 1,800 s (docs/reliability.md). Neither limit is a
# figure the tests assert; they stop a hung test.
export QTEST_FUNCTION_TIMEOUT="${QTEST_FUNCTION_TIMEOUT:-3600000}"
timeout=${WILDOCC_TEST_TIMEOUT:-3600}
cd "$top/build-asan"
rc=0
if [ "$mode" = ci ]; then
  ctest --output-on-failure -j "$jobs" --timeout "$timeout" -R "$ci_tests" -E 'fuzz_(checkpoint|torchscript)_json' "$@" || rc=$?
elif [ "$mode" = core ]; then
  ctest --output-on-failure -j "$jobs" --timeout "$timeout" "$@" || rc=$?
else
  # Every test outside tests/gui as in `core`; then tests/gui's under Xvfb,
  # with two reports that are not ours turned off (docs/reliability.md):
  # strict_string_checks makes ASan demand a NUL after strndup's n bytes,
  # which POSIX does not, and libxkbcommon-x11 strndup()s an xcb atom name
  # while Qt's xcb platform starts (a heap-buffer-overflow report in every GUI
  # test before its first line); and Mesa's EGL and OSMesa drivers leak at
  # exit from modules unloaded before LeakSanitizer can name them, so no
  # suppression can match. ASan's memory checks and UBSan stay on.
  gui_tests=$(cd "$top/build-asan/tests/gui" && ctest -N | sed -n 's/^ *Test *#[0-9]*: *//p' | paste -sd'|')
  ctest --output-on-failure -j "$jobs" --timeout "$timeout" -E "^($gui_tests)\$" "$@" || rc=$?
  (cd "$top/build-asan/tests/gui" &&
     ASAN_OPTIONS="${ASAN_OPTIONS/strict_string_checks=1/strict_string_checks=0}" &&
     ASAN_OPTIONS="${ASAN_OPTIONS/detect_leaks=1/detect_leaks=0}" &&
     export ASAN_OPTIONS &&
     "$top/packaging/with-display.sh" ctest --output-on-failure -j "$jobs" --timeout "$timeout" "$@") || rc=$?
fi
echo "run-asan-tests ($mode): build $((built - start)) s, tests $(( $(date +%s) - built )) s, ctest exit $rc"
exit $rc
