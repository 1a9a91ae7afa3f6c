#!/usr/bin/python3
"""Does eval --lidar rank ground-truth settings as the truth does? (issue 36, item 4)

  lidar_rank.py LIDAR_JSON TRUTH_JSON_PATTERN [--measure score]

LIDAR_JSON: `wildocc eval --lidar SEQ --pred A --pred B ... --json F` over the
settings' folders and, last, the truth folder itself; TRUTH_JSON_PATTERN: the
`wildocc eval --gt TRUTH --pred FOLDER --json` file of each folder, '{}'
standing for the folder's name (e.g. '{}.truth.json'). Prints each setting's
truth geometry IoU and mIoU beside the LiDAR measures, and the Spearman rank
correlation of each measure with each truth metric, the truth folder counted
as IoU 1 (it must come out on top).
"""
import argparse
import json
import pathlib


def ranks(values):
    order = sorted(range(len(values)), key=lambda i: values[i])
    r = [0.0] * len(values)
    i = 0
    while i < len(order):
        j = i
        while j + 1 < len(order) and values[order[j + 1]] == values[order[i]]:
            j += 1
        for k in range(i, j + 1):
            r[order[k]] = (i + j) / 2 + 1
        i = j + 1
    return r


def spearman(a, b):
    ra, rb = ranks(a), ranks(b)
    n = len(a)
    ma, mb = sum(ra) / n, sum(rb) / n
    cov = sum((x - ma) * (y - mb) for x, y in zip(ra, rb))
    va = sum((x - ma) ** 2 for x in ra) ** 0.5
    vb = sum((y - mb) ** 2 for y in rb) ** 0.5
    return cov / (va * vb)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("lidar", type=pathlib.Path)
    parser.add_argument("truth_pattern")
    args = parser.parse_args()
    entries = json.loads(args.lidar.read_text())["lidar"]
    rows = []
    for e in entries:
        name = pathlib.Path(e["pred"]).name
        if name == "wildocc_truth":
            geo, miou = 1.0, 1.0
        else:
            t = json.loads(pathlib.Path(args.truth_pattern.replace("{}", e["pred"])).read_text())
            geo, miou = t["geometry_iou"], t["miou"]
        rows.append((name, geo, miou, e))
    measures = [m for m in ("score", "recall", "free_violation", "depth_agreement", "class_agreement") if m in entries[0]]
    print(f"{'setting':24s} {'geo IoU':>8s} {'mIoU':>8s} " + " ".join(f"{m:>16s}" for m in measures))
    for name, geo, miou, e in rows:
        print(f"{name:24s} {100 * geo:8.2f} {100 * miou:8.2f} " + " ".join(f"{e[m]:16.4f}" for m in measures))
    for m in measures:
        sign = -1 if m == "free_violation" else 1  # lower is better
        values = [sign * e[m] for _, _, _, e in rows]
        print(f"Spearman of {m:16s}: with geometry IoU {spearman(values, [g for _, g, _, _ in rows]):+.3f}, "
              f"with mIoU {spearman(values, [mi for _, _, mi, _ in rows]):+.3f}")


if __name__ == "__main__":
    main()
