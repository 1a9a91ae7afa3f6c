#!/usr/bin/env bash
# Fuzzes every harness of tests/fuzz for SECONDS each, on a scratch copy of its
# seed corpus, and prints one line per harness: executions, exec/s, corpus
# size at the end, findings (crash / leak / timeout / oom inputs).
#
#   tests/fuzz/run.sh SECONDS [HARNESS...]        all harnesses, or the ones named
#   tests/fuzz/run.sh --smoke SECONDS HARNESS     CTest's fuzz_* tests: findings stay in the build
#   WILDOCC_FUZZ_KEEP_GOING=1 tests/fuzz/run.sh SECONDS   libFuzzer's fork mode: a finding is saved
#                                                  and fuzzing goes on (to get past known findings)
#   WILDOCC_FUZZ_RUNS=10000000 tests/fuzz/run.sh 3600   the long run: a harness stops at 10 M
#                                                  executions or an hour, whichever comes first
#
# Build: $WILDOCC_FUZZ_BUILD if set, else build-asan/ (configured with
# `cmake --preset fuzz` when it is not there yet); the harnesses are (re)built
# with -j${WILDOCC_FUZZ_JOBS:-2}. Findings are copied to tests/fuzz/findings/<harness>/
# (smoke: <build>/fuzz-runs/smoke/findings/<harness>/; WILDOCC_FUZZ_WORK moves fuzz-runs). Exit status 1 when any harness
# found something, 2 on a usage or build error.
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"

smoke=0
if [[ "${1:-}" == "--smoke" ]]; then smoke=1; shift; fi
if [[ $# -lt 1 || ! "$1" =~ ^[0-9]+$ ]]; then
  echo "usage: tests/fuzz/run.sh [--smoke] SECONDS [HARNESS...]" >&2
  exit 2
fi
seconds="$1"; shift
build="${WILDOCC_FUZZ_BUILD:-$root/build-asan}"

if [[ $smoke -eq 0 ]]; then
  if [[ ! -f "$build/CMakeCache.txt" ]]; then
    (cd "$root" && cmake --preset fuzz) || exit 2
  fi
  if ! grep -q '^WILDOCC_BUILD_FUZZERS:BOOL=ON' "$build/CMakeCache.txt"; then
    echo "run.sh: $build is not configured with WILDOCC_BUILD_FUZZERS=ON (cmake --preset fuzz)" >&2
    exit 2
  fi
  cmake --build "$build" --target wildocc_fuzzers -- -j"${WILDOCC_FUZZ_JOBS:-2}" || exit 2
fi

harnesses=("$@")
if [[ ${#harnesses[@]} -eq 0 ]]; then
  for f in "$here"/fuzz_*.cpp; do
    name="$(basename "$f" .cpp)"
    [[ -x "$build/tests/fuzz/$name" ]] && harnesses+=("$name")
  done
fi

# Sanitizer settings: stop at the first report with its stack; LeakSanitizer
# skips only the third-party leaks listed (and explained) in the suppressions file.
export ASAN_OPTIONS="${ASAN_OPTIONS:-halt_on_error=1:abort_on_error=1:print_stacktrace=1:detect_leaks=1:allocator_may_return_null=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1:report_error_type=1}"
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$root/packaging/lsan.supp:print_suppressions=0}"
# One thread for TBB / OpenMP / LibTorch: two cores are shared with other jobs.
export OMP_NUM_THREADS=1 TBB_NUM_THREADS=1

# Scratch copies of the corpora, logs, artifacts. The smoke tests have a folder
# of their own: a CTest run's smoke test once wiped the folder of a long run of
# the same harness while it fuzzed, and the long run then reported the smoke
# test's 5-second log as its own.
if [[ $smoke -eq 1 ]]; then work="${WILDOCC_FUZZ_WORK:-$build/fuzz-runs/smoke}"; else work="${WILDOCC_FUZZ_WORK:-$build/fuzz-runs}"; fi
if [[ $smoke -eq 1 ]]; then findings_root="$work/findings"; else findings_root="$here/findings"; fi
status=0
printf '%-24s %12s %9s %8s %8s %s\n' harness executions exec/s seconds corpus findings
for name in "${harnesses[@]}"; do
  exe="$build/tests/fuzz/$name"
  if [[ ! -x "$exe" ]]; then
    printf '%-24s %s\n' "$name" "not built ($exe)"
    status=1
    continue
  fi
  run="$work/$name"
  rm -rf "$run"
  mkdir -p "$run/corpus" "$run/artifacts"
  if [[ -d "$here/corpus/$name" ]]; then cp "$here/corpus/$name"/* "$run/corpus/" 2>/dev/null; fi
  # The OFFOcc harnesses run a network per accepted input: a longer per-input limit.
  timeout_s=20
  [[ "$name" =~ ^fuzz_(checkpoint|torchscript)_json$ ]] && timeout_s=120
  started=$(date +%s)
  mode=()
  [[ "${WILDOCC_FUZZ_KEEP_GOING:-0}" == 1 ]] && mode=(-fork=1 -ignore_crashes=1 -ignore_ooms=1 -ignore_timeouts=1)
  [[ -n "${WILDOCC_FUZZ_RUNS:-}" ]] && mode+=(-runs="$WILDOCC_FUZZ_RUNS")
  "$exe" "${mode[@]}" -max_total_time="$seconds" -rss_limit_mb=2048 -malloc_limit_mb=1024 -timeout="$timeout_s" \
    -print_final_stats=1 -artifact_prefix="$run/artifacts/" "$run/corpus" >"$run/log.txt" 2>&1
  rc=$?
  execs="$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$run/log.txt" | tail -1 | grep -o '[0-9]*$')"
  rate="$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$run/log.txt" | tail -1 | grep -o '[0-9]*$')"
  if [[ -z "$execs" ]]; then  # killed before the final stats: the last status line
    execs="$(grep -o '^#[0-9]*' "$run/log.txt" | tail -1 | tr -d '#')"
    rate="$(grep -o 'exec/s:\? [0-9]*' "$run/log.txt" | tail -1 | grep -o '[0-9]*$')"
  fi
  # Fork mode's status lines give per-job rates: the run's own average instead.
  if [[ -n "$execs" && ( -z "$rate" || "$rate" == 0 ) ]]; then
    rate=$(( execs / ( $(date +%s) - started > 0 ? $(date +%s) - started : 1 ) ))
  fi
  corpus_files="$(find "$run/corpus" -type f | wc -l)"
  found=()
  for f in "$run/artifacts"/*; do
    [[ -f "$f" ]] || continue
    case "$(basename "$f")" in crash-*|leak-*|timeout-*|oom-*|deadly-*) found+=("$(basename "$f")") ;; esac
  done
  if [[ ${#found[@]} -eq 0 && $rc -ne 0 ]]; then found+=("exit-status-$rc (see $run/log.txt)"); fi
  if [[ ${#found[@]} -gt 0 ]]; then
    status=1
    mkdir -p "$findings_root/$name"
    for f in "$run/artifacts"/*; do [[ -f "$f" ]] && cp "$f" "$findings_root/$name/"; done
    cp "$run/log.txt" "$findings_root/$name/log-$(date +%Y%m%d-%H%M%S).txt"
  fi
  # A harness that crashed (or a fork-mode child) leaves its scratch folder: remove those of dead processes.
  for d in /dev/shm/wildocc-fuzz-* "${TMPDIR:-/tmp}"/wildocc-fuzz-*; do
    [[ -d "$d" ]] && ! kill -0 "${d##*-}" 2>/dev/null && rm -rf "$d"
  done
  printf '%-24s %12s %9s %8s %8s %s\n' "$name" "${execs:-?}" "${rate:-?}" "$(( $(date +%s) - started ))" "$corpus_files" \
    "$([[ ${#found[@]} -eq 0 ]] && echo none || echo "${found[*]} -> $findings_root/$name/")"
done
exit $status
