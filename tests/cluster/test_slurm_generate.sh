#!/usr/bin/env bash
# Sharded generation on a real (single-node) Slurm cluster, against one
# machine's run:
#  1. a 4-task array (packaging/slurm/submit-generate.sh) over a 4-window
#     synthetic sequence writes the same files as `wildocc generate` alone;
#  2. one task of a second array is killed mid-run (scancel JOB_1): --merge
#     names the missing window and the command that redoes it; the array is
#     submitted again, and the result is again identical, with no file of the
#     killed task left half-written.
#   tests/cluster/test_slurm_generate.sh WILDOCC_BINARY
# Needs root (slurmd runs the jobs as root here) and slurm-wlm + munge.
set -euo pipefail
# shellcheck source=tests/cluster/test_setup.sh
source "$(dirname "${BASH_SOURCE[0]}")/test_setup.sh" "$1" slurm

"$here/slurm_cluster.sh" start "$cluster"
# shellcheck disable=SC1091
source "$cluster/env"
cd "$work"

# Four windows of four scans, cheap depths: what is written matters here, not how good it is.
"$wildocc" synth --out world --scans 16 --columns 512 --image-every 0 --no-truth > /dev/null 2>&1
flags=(--window 4 --depth-ground 6 --depth-non-ground 7)
"$wildocc" --threads 1 generate world/00000 --out alone "${flags[@]}" --quiet > alone.log

# Compares every label file of two outputs (manifests hold timings; parts/ and .wildocc/ are bookkeeping).
same_files() {
  local a="$1" b="$2" n=0
  for f in "$a"/*.npy "$a"/*_vote.npz "$a"/*_masks.npz "$a"/grid.yaml; do
    cmp -s "$f" "$b/$(basename "$f")" || fail "$(basename "$f") differs between $a and $b"
    n=$((n + 1))
  done
  local nb
  nb=$(find "$b" -maxdepth 1 -type f ! -name manifest.json | wc -l)
  [[ $nb -eq $n ]] || fail "$b holds $nb files, $a $n"
  echo "$n files identical ($a, $b)"
}

# Waits for every task of job $1 to leave the queue.
wait_job() {
  for _ in $(seq 600); do
    [[ -z "$(squeue -h -j "$1" -o %i 2>/dev/null)" ]] && return 0
    sleep 0.5
  done
  fail "job $1 still queued after 300 s"
}

export WILDOCC="$wildocc" SBATCH_FLAGS="--cpus-per-task=1 --chdir=$work --output=$work/task-%A_%a.out"
# 1. The array against the one-machine run.
started=$(date +%s.%N)
job=$("$root/packaging/slurm/submit-generate.sh" world/00000 "$work/sharded" 4 "${flags[@]}" 2> plan1.txt)
wait_job "$job"
echo "array of 4 tasks: $(awk -v a="$started" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }') s"
"$wildocc" generate --merge "$work/sharded" || fail "merge of a complete array failed"
same_files alone sharded

# 2. Kill one task as soon as it has started (its part record exists, its window is not done).
job=$("$root/packaging/slurm/submit-generate.sh" world/00000 "$work/killed" 4 "${flags[@]}" 2> plan2.txt)
for _ in $(seq 600); do
  [[ -f "$work/killed/parts/part-0001-of-0004.json" ]] && break
  sleep 0.05
done
[[ -f "$work/killed/parts/part-0001-of-0004.json" ]] || fail "task 1 never started"
scancel "${job}_1"
wait_job "$job"
if "$wildocc" generate --merge "$work/killed" > merge-killed.txt; then
  fail "merge passed with task 1 killed: $(cat merge-killed.txt)"
fi
cat merge-killed.txt
grep -q "^missing: .*(part 1 of 4" merge-killed.txt || fail "merge does not name part 1's window"
grep -q "^redo: .* --shard 1/4$" merge-killed.txt || fail "merge gives no redo command for part 1"
[[ ! -f "$work/killed/manifest.json" ]] || fail "a manifest claims the incomplete run"
# Resubmitted: the finished parts skip their scans, part 1 does its window again.
job=$("$root/packaging/slurm/submit-generate.sh" world/00000 "$work/killed" 4 "${flags[@]}" 2> plan3.txt)
wait_job "$job"
"$wildocc" generate --merge "$work/killed" || fail "merge after the resubmission failed"
same_files alone killed
leftovers=$(find "$work/killed" -name '*.tmp-*' | wc -l)
[[ $leftovers -eq 0 ]] || fail "$leftovers temporary files left behind"
grep -h "part .* of 4:" "$work"/task-"$job"_*.out || true
echo "PASS"
