#!/usr/bin/env bash
# Configures and builds WildOcc Studio in build/ (Release with debug info).
set -euo pipefail
top=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
jobs=${WILDOCC_JOBS:-$(nproc)}
cmake -S "$top" -B "$top/build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo
cmake --build "$top/build" -j "$jobs"
