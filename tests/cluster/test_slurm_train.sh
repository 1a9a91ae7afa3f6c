#!/usr/bin/env bash
# Multi-process OFFOcc training under srun on a single-node Slurm cluster:
#  1. packaging/slurm/train.sbatch with 2 tasks of batch 1: both ranks end
#     with the same parameter checksum, and their loss curve follows one
#     process of batch 2 over the same scans (within 2 % per epoch);
#  2. a rank whose master is missing or unreachable fails with one clear line.
#   tests/cluster/test_slurm_train.sh WILDOCC_BINARY
# Needs root (slurmd runs the jobs as root here) and slurm-wlm + munge.
set -euo pipefail
# shellcheck source=tests/cluster/test_setup.sh
source "$(dirname "${BASH_SOURCE[0]}")/test_setup.sh" "$1" train
cd "$work"

"$wildocc" synth --quiet --out world --scans 8 --columns 512 --image-size 160x96 > /dev/null 2>&1
"$wildocc" generate --quiet world/00000 --out gt --depth-ground 6 --depth-non-ground 7 > /dev/null
train=(train --config tiny --train world/00000:gt --epochs 2 --seed 3 --quiet)

# 1. One process of batch 2, then two ranks of batch 1 through the shipped script.
"$wildocc" --threads 1 "${train[@]}" --batch 2 --out single > single.txt
"$here/slurm_cluster.sh" start "$cluster"
# shellcheck disable=SC1091
source "$cluster/env"
WILDOCC="$wildocc" sbatch --wait --ntasks=2 --cpus-per-task=1 --chdir="$work" --output="$work/multi.txt" \
  "$root/packaging/slurm/train.sbatch" "${train[@]:1}" --batch 1 --out multi > /dev/null || { cat multi.txt; fail "the 2-rank job failed"; }
cat multi.txt
mapfile -t sums < <(sed -n 's/^rank \([01]\) of 2 parameter checksum \([0-9a-f]*\)$/\2/p' multi.txt)
[[ ${#sums[@]} -eq 2 ]] || fail "expected a checksum line from each of 2 ranks"
[[ "${sums[0]}" == "${sums[1]}" ]] || fail "the ranks' weights differ: ${sums[*]}"
[[ -f multi/checkpoint.json && -f multi/log.csv ]] || fail "rank 0 wrote no checkpoint"
# The loss per epoch (log.csv column 2; the pasted rows are two logs of NF / 2 columns each)
# of two ranks x batch 1 against one process x batch 2.
paste -d, <(tail -n +2 single/log.csv) <(tail -n +2 multi/log.csv) | awk -F, '
  { m = NF / 2 + 2; d = ($2 - $m) / $2; if (d < 0) d = -d
    printf "epoch %d: loss %.5f (1 x batch 2) vs %.5f (2 x batch 1), %.3f %%\n", $1, $2, $m, 100 * d
    if (d > 0.02) bad = 1; n++ }
  END { exit (bad || n != 2) }' || fail "the 2-rank loss curve leaves 2 % of the 1-process one"

# 2. Refusals: one line each, and no checkpoint.
set +e
missing=$(WORLD_SIZE=2 RANK=1 "$wildocc" "${train[@]}" --out refused 2>&1)
status=$?
started=$(date +%s.%N)
unreachable=$(WORLD_SIZE=2 RANK=1 MASTER_ADDR=127.0.0.1 MASTER_PORT=9 WILDOCC_DIST_TIMEOUT=3 "$wildocc" "${train[@]}" --out refused 2>&1)
status2=$?
set -e
echo "unreachable master: refused after $(awk -v a="$started" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }') s"
[[ $status -ne 0 && "$missing" == "error: "*"needs MASTER_ADDR"* ]] || fail "missing MASTER_ADDR: $missing"
[[ $status2 -ne 0 && "$unreachable" == "error: rank 1 of 2: could not reach the master at 127.0.0.1:9"* ]] || fail "unreachable: $unreachable"
[[ $(echo "$unreachable" | wc -l) -eq 1 ]] || fail "the refusal is more than one line: $unreachable"
[[ ! -e refused/checkpoint.json ]] || fail "a refused rank wrote a checkpoint"
echo "PASS"
