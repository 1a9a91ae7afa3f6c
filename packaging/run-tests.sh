#!/usr/bin/env bash
# Installs the dependencies, builds, and runs every test (GUI tests under
# Xvfb with Mesa software rendering when there is no display).
set -euo pipefail
top=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$top/packaging/install-deps.sh"
"$top/packaging/build.sh"
cd "$top/build"
rc=0
"$top/packaging/with-display.sh" ctest --output-on-failure -j "${WILDOCC_JOBS:-$(nproc)}" || rc=$?
# Then what CI affords under ASan + UBSan (clang-14, build-asan/): the fast core
# tests and the fuzz smoke tests (docs/reliability.md). WILDOCC_SKIP_ASAN=1 skips it.
if [ "${WILDOCC_SKIP_ASAN:-0}" != 1 ]; then
  "$top/packaging/run-asan-tests.sh" ci || rc=$?
fi
# The .deb packages built, installed into this machine and run from /usr/bin
# (docs/packaging.md). Needs root (apt-get); WILDOCC_SKIP_PACKAGE=1 skips it.
if [ "${WILDOCC_SKIP_PACKAGE:-0}" != 1 ]; then
  "$top/packaging/test-installed-package.sh" "$top/build" || rc=$?
fi
exit $rc
