#!/usr/bin/env bash
# The pictures of docs/images/, made by the project from a small synthetic
# world (20 scans): the studio comparing generated labels with the truth, the
# pipeline's window layers (aggregate, ground and non-ground meshes), the
# difference and error-cause layers, a prediction overlay, the same scan with
# no X server, and the CLI's charts (eval --plot, bench generate --plot). Run it again when the look changes; test_doc_images
# checks that it runs (not the pixels).
#   packaging/make-doc-images.sh [BUILD_DIR] [OUT_DIR]   (default build/, docs/images/)
set -euo pipefail
top=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=$(cd "${1:-$top/build}" && pwd)
out=${2:-$top/docs/images}
mkdir -p "$out"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cli="$build/app/cli/wildocc"
studio() { "$top/packaging/with-display.sh" "$build/app/studio/wildocc-studio" -geometry 1200x720 "$@"; }
"$cli" synth --out "$work" --size plot --image-size 480x300 --seed 7 >/dev/null
seq="$work/00000"
"$cli" generate "$seq" --out "$work/labels" --save-intermediate --quiet >/dev/null
"$cli" baseline lidar "$seq" --out "$work/lidar-copy" --quiet >/dev/null
scan=10
studio "$seq" --scan $scan --labels "$work/labels" --compare --screenshot "$out/studio-compare.png"
studio "$seq" --scan $scan --labels "$work/labels" --layer none --window-layer ground --window-layer non-ground \
  --screenshot "$out/window-meshes.png"
studio "$seq" --scan $scan --labels "$work/labels" --layer difference --screenshot "$out/difference-layer.png"
studio "$seq" --scan $scan --labels "$work/labels" --layer causes --screenshot "$out/error-causes.png"
studio "$seq" --scan $scan --labels "$work/labels" --predictions "$work/lidar-copy" --layer prediction-diff \
  --screenshot "$out/prediction-overlay.png"
env -u DISPLAY "$build/app/render/wildocc-render" "$seq" --scan $scan --layer labels --labels "$work/labels" \
  --out "$out/render-labels.png" >/dev/null
"$cli" eval --gt "$seq/wildocc_truth" --pred "$work/labels" --quiet --plot "$out/eval-plot.png" >/dev/null
"$cli" bench generate --work "$work/bench" --scans 20 --plot "$out/bench-generate-plot.png" >/dev/null 2>&1
# 256 colours are plenty for flat-shaded voxels and charts, and take the eight
# pictures from 1.1 MB to about 0.36 MB (pngquant, Debian's); look at them after.
for image in "$out"/*.png; do
  pngquant --quality 60-90 --speed 1 --strip --force --output "$image" "$image"
done
du -ch "$out"/*.png | tail -1
