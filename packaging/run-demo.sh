#!/usr/bin/env bash
# The main job on its built-in default: installs the dependencies, builds,
# synthesizes a small off-road sequence with its exact ground truth, and opens
# the studio on it — or, with no display, writes screenshots of it.
set -euo pipefail
top=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$top/packaging/install-deps.sh"
"$top/packaging/build.sh"
demo=${WILDOCC_DEMO_DIR:-$top/wildocc-demo}
bin="$top/build/app"
if [ ! -f "$demo/00000/synth.yaml" ]; then
  "$bin/cli/wildocc" synth --out "$demo" --size small
fi
"$bin/cli/wildocc" info -q "$demo/00000"
# The ground-truth pipeline on it (resumable: a rerun skips finished scans),
# scored against the exact truth on the voxels the LiDAR observed.
"$bin/cli/wildocc" generate "$demo/00000" --out "$demo/generated"
"$bin/cli/wildocc" eval --gt "$demo/00000/wildocc_truth" --pred "$demo/generated" --mask mask_lidar -q
if [ -n "${DISPLAY:-}" ] && xdpyinfo >/dev/null 2>&1; then
  exec "$bin/studio/wildocc-studio" "$demo/00000" --labels "$demo/generated"
fi
mkdir -p "$demo/screenshots"
for scan in 0 100 199; do
  "$top/packaging/with-display.sh" "$bin/studio/wildocc-studio" "$demo/00000" --scan $scan \
    --labels "$demo/generated" --screenshot "$demo/screenshots/studio-scan-$scan.png"
done
"$top/packaging/with-display.sh" "$bin/studio/wildocc-studio" "$demo/00000" --scan 100 --labels "$demo/generated" \
  --layer difference --compare --screenshot "$demo/screenshots/studio-compare-scan-100.png"
# The same view with no X server at all (EGL + Mesa).
"$bin/render/wildocc-render" "$demo/00000" --scan 100 --layer labels --labels "$demo/generated" \
  --out "$demo/screenshots/render-labels-scan-100.png"
"$bin/render/wildocc-render" "$demo/00000" --scan 100 --layer truth --out "$demo/screenshots/render-truth-scan-100.png"
echo "no display: screenshots are in $demo/screenshots/"
