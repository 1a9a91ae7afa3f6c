#!/usr/bin/env bash
# packaging/make-doc-images.sh runs and writes every picture docs/ links to
# (not their pixels: those change with the look), and that they stay small.   check_doc_images.sh BUILD_DIR
set -euo pipefail
top=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$top/packaging/make-doc-images.sh" "$1" "$out"
for image in $(grep -oh 'images/[a-z-]*\.png' "$top/README.md" "$top"/docs/*.md | sort -u); do
  [[ -s "$out/${image#images/}" ]] || { echo "FAIL: the script wrote no ${image#images/}" >&2; exit 1; }
  echo "ok: ${image#images/}"
done
# The README's pictures stay small enough to load at once: a few hundred kB in all.
total_kb=$(du -ck "$out"/*.png | tail -1 | cut -f1)
(( total_kb <= 600 )) || { echo "FAIL: the pictures take ${total_kb} kB (at most 600)" >&2; exit 1; }
echo "ok: ${total_kb} kB in all"
