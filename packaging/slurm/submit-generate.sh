#!/bin/bash
# Submits a sharded `wildocc generate` as a Slurm job array: PARTS tasks, each
# asking for the memory `--plan` estimates for the largest window (x1.5, + 1 GB).
#   packaging/slurm/submit-generate.sh INPUT OUT PARTS [generate flags...]
# Environment: WILDOCC (the binary, default wildocc on PATH), SBATCH_FLAGS
# (more sbatch flags, e.g. "--partition=cpu --time=02:00:00" or "--wait").
# Prints the job id; when the array is done, run: wildocc generate --merge OUT
set -euo pipefail
if [[ $# -lt 3 || ! "$3" =~ ^[1-9][0-9]*$ ]]; then
  echo "usage: submit-generate.sh INPUT OUT PARTS [generate flags...]" >&2
  exit 2
fi
input="$1" out="$2" parts="$3"
shift 3
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
wildocc="${WILDOCC:-$(command -v wildocc || true)}"
[[ -x "$wildocc" ]] || { echo "submit-generate: no wildocc binary (set WILDOCC)" >&2; exit 2; }
plan="$("$wildocc" generate "$input" --out "$out" --plan --shards "$parts" "$@")"
echo "$plan" | tail -n 5 >&2
gb="$(echo "$plan" | sed -n 's/.*peak memory per part \([0-9.]*\) GB.*/\1/p')"
[[ -n "$gb" ]] || { echo "submit-generate: --plan gave no memory estimate" >&2; exit 1; }
mem_mb="$(awk -v gb="$gb" 'BEGIN { printf "%d", (gb * 1.5 + 1) * 1024 }')"
# shellcheck disable=SC2086  # SBATCH_FLAGS is a list of flags
WILDOCC="$wildocc" sbatch --parsable --export=ALL --array="0-$((parts - 1))" --mem="${mem_mb}M" ${SBATCH_FLAGS:-} \
  "$here/generate.sbatch" "$input" --out "$out" "$@"
