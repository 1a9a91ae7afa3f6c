# Sourced by the cluster tests: WILDOCC_BINARY made absolute, the repository,
# a scratch folder (kept with WILDOCC_KEEP_TEST_DIR=1) and the cluster inside
# it, stopped on exit however the test ends.
#   source "$(dirname "${BASH_SOURCE[0]}")/test_setup.sh" WILDOCC_BINARY NAME
wildocc="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
work="$(mktemp -d "/tmp/wildocc-$2-test.XXXXXX")"
cluster="$work/cluster"
fail() { echo "FAIL: $*" >&2; exit 1; }
cleanup() {
  "$here/slurm_cluster.sh" stop "$cluster" || true
  if [[ "${WILDOCC_KEEP_TEST_DIR:-0}" != 1 ]]; then rm -rf "$work"; fi
}
trap cleanup EXIT
