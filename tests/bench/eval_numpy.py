#!/usr/bin/env python3
"""An independent scorer of two folders of WildOcc .npy grids (SPEC section 6),
for cross-checking and timing `wildocc eval` (tests/bench/bench_eval.sh,
test_cli's eval_agrees_with_the_numpy_reference).

  eval_numpy.py GT_DIR PRED_DIR [X Y Z]     grid size, default the paper's 100 x 100 x 40

Rows are [i, j, k, label] of the occupied voxels (label 0 = noise: ignored);
every other voxel is empty (0). An Occ3D .npz holds a dense 'semantics' array
(free = 17); only that array is read. Truth 255 is dropped from every count, a
predicted 255 counts as empty. Geometry IoU on occupied vs empty; per-class
IoU_c = cm[c][c] / (row_c + col_c - cm[c][c]); mIoU over classes 1-7.
Prints one line: scans N geometry_iou G miou M (percent)."""
import os
import sys

import numpy as np

EMPTY, IGNORE, CLASSES = 0, 255, 256


def dense(path, shape):
    if path.endswith(".npz"):  # Occ3D: a dense 'semantics' array, free = 17
        grid = np.load(path)["semantics"].reshape(-1).astype(np.int64)
        grid[grid == 17] = 0
        return grid
    rows = np.load(path)
    grid = np.zeros(shape[0] * shape[1] * shape[2], dtype=np.int64)
    labels = rows[:, 3].astype(np.int64)
    labels[labels == 0] = IGNORE
    grid[(rows[:, 0] * shape[1] + rows[:, 1]) * shape[2] + rows[:, 2]] = labels
    return grid


def main():
    if len(sys.argv) not in (3, 6):
        sys.exit(__doc__)
    gt, pred = sys.argv[1], sys.argv[2]
    shape = tuple(int(n) for n in sys.argv[3:6]) if len(sys.argv) == 6 else (100, 100, 40)
    def grids(folder):
        return {f[:-4]: os.path.join(folder, f) for f in os.listdir(folder)
                if (f.endswith(".npy") or (f.endswith(".npz") and not f.endswith("_masks.npz") and not f.endswith("_vote.npz")))
                and not f.endswith("_vote.npy")}
    truths, preds = grids(gt), grids(pred)
    stems = sorted(truths)
    missing = [s for s in stems if s not in preds]
    if missing:
        sys.exit("no prediction for " + missing[0])
    cm = np.zeros(CLASSES * CLASSES, dtype=np.int64)
    for f in stems:
        t, p = dense(truths[f], shape), dense(preds[f], shape)
        keep = t != IGNORE
        p = np.where(p == IGNORE, EMPTY, p)
        cm += np.bincount(t[keep] * CLASSES + p[keep], minlength=CLASSES * CLASSES)
    cm = cm.reshape(CLASSES, CLASSES)
    tp = cm[1:, 1:].sum()
    geometry = tp / (cm[1:, :].sum() + cm[:, 1:].sum() - tp)
    ious = [cm[c, c] / (cm[c, :].sum() + cm[:, c].sum() - cm[c, c]) for c in range(1, 8)]
    print("scans %d geometry_iou %.4f miou %.4f" % (len(stems), 100 * geometry, 100 * np.nanmean(ious)))


if __name__ == "__main__":
    main()
