#!/usr/bin/env bash
# Installs the dependencies, builds, and runs every test (GUI tests under
# Xvfb with Mesa software rendering when there is no display).
set -euo pipefail
top=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$top/packaging/install-deps.sh"
"$top/packaging/build.sh"
cd "$top/build"
"$top/packaging/with-display.sh" ctest --output-on-failure -j "${WILDOCC_JOBS:-$(nproc)}"
