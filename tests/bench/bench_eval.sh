#!/usr/bin/env bash
# Times `wildocc eval` against the numpy reference scorer on the same two
# folders of WildOcc .npy grids, in one run, and checks that they agree.
#   tests/bench/bench_eval.sh WILDOCC GT_DIR PRED_DIR [RUNS]
set -euo pipefail
[[ $# -ge 3 ]] || { echo "usage: bench_eval.sh WILDOCC GT_DIR PRED_DIR [RUNS]" >&2; exit 2; }
wildocc="$1" gt="$2" pred="$3" runs="${4:-5}"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
json="$(mktemp)"
trap 'rm -f "$json"' EXIT
median() { sort -n | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }'; }
seconds() { local s; s=$(date +%s.%N); "$@" > /dev/null; awk -v a="$s" -v b="$(date +%s.%N)" 'BEGIN { printf "%.3f\n", b - a }'; }
ours=$(for _ in $(seq "$runs"); do seconds "$wildocc" eval -q --gt "$gt" --pred "$pred" --json "$json"; done | median)
theirs=$(for _ in $(seq "$runs"); do seconds /usr/bin/python3 "$here/eval_numpy.py" "$gt" "$pred"; done | median)
reference=$(/usr/bin/python3 "$here/eval_numpy.py" "$gt" "$pred")
mine=$(/usr/bin/python3 -c "import json; j = json.load(open('$json')); print('%.4f %.4f' % (100 * j['geometry_iou'], 100 * j['miou']))")
echo "wildocc eval:  median of $runs: $ours s   geometry IoU / mIoU $mine"
echo "numpy (same sums): $theirs s   $reference"
awk -v a="$ours" -v b="$theirs" 'BEGIN { printf "wildocc eval is %.2fx the numpy script'"'"'s speed\n", b / a }'
read -r g m <<< "$mine"
echo "$reference" | awk -v g="$g" -v m="$m" '{ if ($4 - g > 1e-3 || g - $4 > 1e-3 || $6 - m > 1e-3 || m - $6 > 1e-3) { print "DISAGREE"; exit 1 } }'
