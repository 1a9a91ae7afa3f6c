#!/usr/bin/env bash
# Builds the .deb packages from the build tree, installs them with apt-get,
# and runs the installed binaries from /usr/bin in an empty folder: synth →
# generate → eval, wildocc-render to a PNG with no display, the studio's
# screenshot under Xvfb, a labels folder's manifest opened by the studio;
# then lintian (no errors) and the desktop files' validators. As root.
#   packaging/test-installed-package.sh [BUILD_DIR]     (default build/)
set -euo pipefail
top=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=$(cd "${1:-$top/build}" && pwd)
rm -rf "$build/packages"
(cd "$build" && cpack -G DEB >/dev/null)
debs=("$build"/packages/*.deb)
echo "packages: ${debs[*]##*/}"
DEBIAN_FRONTEND=noninteractive apt-get install -y -q --reinstall "${debs[@]}" >/dev/null

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
for bin in wildocc wildocc-offocc wildocc-render wildocc-studio; do
  [[ "$(command -v $bin)" == /usr/bin/$bin ]] || { echo "FAIL: $bin is not installed in /usr/bin" >&2; exit 1; }
done
/usr/bin/wildocc --version
/usr/bin/wildocc synth --out world --scans 6 --columns 1024 --image-size 160x96 -q 2>/dev/null || /usr/bin/wildocc synth --out world --scans 6 --columns 1024 --image-size 160x96
/usr/bin/wildocc generate world/00000 --out labels --window 6 -q
/usr/bin/wildocc eval --gt world/00000/wildocc_truth --pred labels -q --plot eval.png | grep -E "geometry IoU|mIoU"
[[ -s eval.png ]] || { echo "FAIL: eval --plot wrote no picture (its helper: /usr/libexec/wildocc/wildocc-plot)" >&2; exit 1; }
/usr/bin/wildocc train --help >/dev/null  # the OFFOcc helper answers through the CLI
for gl in egl osmesa; do  # headless through either OpenGL context
  env -u DISPLAY /usr/bin/wildocc-render world/00000 --scan 3 --layer labels --labels labels --gl $gl --out render-$gl.png
  [[ -s render-$gl.png ]] || { echo "FAIL: wildocc-render --gl $gl wrote no image" >&2; exit 1; }
done
"$top/packaging/with-display.sh" /usr/bin/wildocc-studio world/00000 --scan 2 --labels labels --screenshot studio.png
"$top/packaging/with-display.sh" /usr/bin/wildocc-studio labels/manifest.json --scan 2 --screenshot from-manifest.png
ls -la ./*.png
# python3-wildocc from /usr/lib/python3/dist-packages alone: no PYTHONPATH, run from this empty folder.
if ls "$build"/packages/python3-wildocc_*.deb >/dev/null 2>&1; then
  env -u PYTHONPATH /usr/bin/python3 -c "
import wildocc
assert wildocc.__file__.startswith('/usr/lib/python3/dist-packages/wildocc/'), wildocc.__file__
print('python3-wildocc:', wildocc.evaluate('world/00000/wildocc_truth', 'labels')['miou'])
# generate loads the installed Poisson plugin (/usr/lib/<arch>/wildocc) and writes the CLI's bytes.
wildocc.generate('world/00000', 'pylabels', window=6)
assert open('pylabels/000003.npy', 'rb').read() == open('labels/000003.npy', 'rb').read()
print('python3-wildocc: generate wrote the CLI\'s grids')"
fi
# Nothing of the build or source tree was read: the run worked from /usr alone.
man -w wildocc-generate >/dev/null && man -w wildocc-studio >/dev/null
bash -c 'source /usr/share/bash-completion/completions/wildocc && COMP_WORDS=(wildocc gene) COMP_CWORD=1 && _wildocc && [[ "${COMPREPLY[*]}" == generate ]]'
desktop-file-validate /usr/share/applications/wildocc-studio.desktop
appstreamcli validate --no-net /usr/share/metainfo/io.github.wildocc.Studio.metainfo.xml >/dev/null
if lintian --tag-display-limit 0 "${debs[@]}" | tee lintian.txt | grep -q '^E:'; then
  cat lintian.txt
  echo "FAIL: lintian reports errors" >&2
  exit 1
fi
echo "lintian warnings: $(grep -c '^W:' lintian.txt || true)"
echo "installed package: OK"
