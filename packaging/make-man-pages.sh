#!/usr/bin/env bash
# Writes the man pages from the executables' own --help and --version
# (help2man), gzipped: wildocc.1.gz, one wildocc-SUBCOMMAND.1.gz per
# subcommand, and wildocc-studio.1.gz, wildocc-render.1.gz when given.
#   packaging/make-man-pages.sh OUT_DIR WILDOCC [WILDOCC_RENDER] [WILDOCC_STUDIO]
set -euo pipefail
out="$1"; wildocc="$2"; render="${3:-}"; studio="${4:-}"
mkdir -p "$out"
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
man() {  # NAME DESCRIPTION COMMAND...
  local name="$1" what="$2"; shift 2
  printf '#!/bin/sh\nexec %s "$@"\n' "$*" > "$tmp/$name"
  chmod +x "$tmp/$name"
  # The page's title is the first word of the version line: the subcommand's own name.
  local version; version="$("$@" --version 2>/dev/null | head -1 | cut -d' ' -f2-)"
  help2man --no-info --no-discard-stderr --name="$what" --version-string="$name $version" \
    --output="$out/$name.1" "$tmp/$name"
  gzip -9nf "$out/$name.1"  # Debian installs man pages compressed, without a timestamp
}
man wildocc "build, inspect and convert 3D semantic occupancy ground truth" "$wildocc"
# Subcommands: the names under "Subcommands:" in wildocc --help.
"$wildocc" --help | sed -n '/^Subcommands:/,$p' | tail -n +2 | while read -r sub description; do
  [[ -n "$sub" ]] || continue
  man "wildocc-$sub" "$description" "$wildocc" "$sub"
done
if [[ -n "$render" ]]; then man wildocc-render "render a scan's occupancy to PNG without a display" "$render"; fi
if [[ -n "$studio" ]]; then QT_QPA_PLATFORM=offscreen man wildocc-studio "inspect and correct occupancy ground truth" "$studio"; fi
