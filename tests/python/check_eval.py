#!/usr/bin/env python3
"""Cross-checks `wildocc eval --mask all --rayiou` against an independent numpy
computation of the same definitions (docs/evaluation.md), on a small synthetic
world's truth and predictions made from it:

  check_eval.py WILDOCC TMPDIR

Voxel variants: a confusion matrix over the voxels where the truth is not 255
and every mask of the variant is 1 (outside: where the product is 0); a
predicted 255 counts as empty; geometry IoU on occupied vs empty, mIoU the
NaN-mean of the per-class IoU over the evaluated classes 1-7.

RayIoU: each query ray is cut at every voxel boundary plane it crosses; the
pieces of positive length, in order, give the voxels it passes through (the
piece's midpoint names it), so this walk shares no code or method with the
C++ one. The first voxel that is not free (truth) or not free and not 255
(prediction) stops the ray; its depth is where the piece starts. A ray the
truth does not stop, or stops at 255, is not scored. Agreement: the same
class, depths less than 1, 2 or 4 m apart. Origins: the scan's own (the truth
folder here lies beside no sequence). Exits non-zero on any difference."""
import json
import math
import os
import shutil
import subprocess
import sys

import numpy as np

FREE, IGNORE = 17, 255  # the Occ3D files' free id; ignore
EVALUATED = list(range(1, 8))
DIMS = (100, 100, 40)
GRID_MIN = np.array([0.0, -10.0, -2.0])
VOXEL = 0.2
THRESHOLDS = (1.0, 2.0, 4.0)
VARIANTS = {"none": [], "lidar": ["mask_lidar"], "camera": ["mask_camera"], "lidar_and_camera": ["mask_lidar", "mask_camera"]}


def directions():
    pitches = [-(math.pi / 2 - math.atan(k + 1)) for k in range(10)]
    while pitches[-1] < 16.6 * math.pi / 180:
        pitches.append(pitches[-1] + (pitches[-1] - pitches[-2]))
    rays = []
    for p in pitches:
        for az in range(360):
            a = az * math.pi / 180
            rays.append((math.cos(p) * math.cos(a), math.cos(p) * math.sin(a), math.sin(p)))
    d = np.array(rays, dtype=np.float32).astype(np.float64)
    return d / np.linalg.norm(d, axis=1, keepdims=True)


def first_hits(labels, origin, dirs, stops):
    """Per ray: the label and depth of the first voxel `stops` accepts (label 0: none)."""
    far = 2 * np.linalg.norm(np.array(DIMS) * VOXEL) + np.linalg.norm(origin - (GRID_MIN + np.array(DIMS) * VOXEL / 2))
    a = (origin - GRID_MIN) / VOXEL
    d = dirs * (far / VOXEL)  # segment a + t·d, t in [0, 1]
    cuts = [np.zeros((len(d), 1)), np.ones((len(d), 1))]
    for axis in range(3):
        planes = np.arange(DIMS[axis] + 1, dtype=np.float64)
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (planes[None, :] - a[axis]) / d[:, axis][:, None]
        t[~np.isfinite(t) | (t <= 0) | (t >= 1)] = 2.0
        cuts.append(t)
    t = np.sort(np.concatenate(cuts, axis=1), axis=1)
    lo, hi = t[:, :-1], t[:, 1:]
    piece = (hi - lo > 1e-12) & (hi <= 1.0)
    mid = (lo + hi) / 2
    points = a[None, None, :] + mid[:, :, None] * d[:, None, :]
    v = np.floor(points).astype(np.int64)
    inside = piece & np.all((v >= 0) & (v < np.array(DIMS)), axis=2)
    flat = np.where(inside, (v[..., 0] * DIMS[1] + v[..., 1]) * DIMS[2] + v[..., 2], 0)
    lab = np.where(inside, labels.reshape(-1)[flat], 0)
    stop = stops(lab) & inside
    hit = stop.any(axis=1)
    first = np.argmax(stop, axis=1)
    rows = np.arange(len(d))
    return np.where(hit, lab[rows, first], 0), np.where(hit, lo[rows, first] * far, 0.0)


def rayiou_counts(truth, pred, dirs, counts):
    t_label, t_depth = first_hits(truth, np.zeros(3), dirs, lambda l: l != 0)
    p_label, p_depth = first_hits(pred, np.zeros(3), dirs, lambda l: (l != 0) & (l != IGNORE))
    scored = (t_label != 0) & (t_label != IGNORE)
    t_label, t_depth, p_label, p_depth = t_label[scored], t_depth[scored], p_label[scored], p_depth[scored]
    counts["rays"] += int(scored.sum())
    for c in EVALUATED:
        counts["truth"][c] += int((t_label == c).sum())
        counts["pred"][c] += int((p_label == c).sum())
        for n, thr in enumerate(THRESHOLDS):
            counts["agree"][n][c] += int(((t_label == c) & (p_label == c) & (np.abs(p_depth - t_depth) < thr)).sum())


def rayiou_figures(counts):
    per = []
    for n in range(len(THRESHOLDS)):
        ious = []
        for c in EVALUATED:
            denom = counts["truth"][c] + counts["pred"][c] - counts["agree"][n][c]
            ious.append(counts["agree"][n][c] / denom if denom > 0 else float("nan"))
        per.append(ious)
    return float(np.nanmean(per)), [float(np.nanmean(p)) for p in per]


def voxel_figures(cm):
    tp = cm[1:, 1:].sum()
    denom = cm[1:, :].sum() + cm[:, 1:].sum() - tp
    geometry = tp / denom if denom else float("nan")
    ious = []
    for c in EVALUATED:
        d = cm[c, :].sum() + cm[:, c].sum() - cm[c, c]
        ious.append(cm[c, c] / d if d else float("nan"))
    return float(geometry), float(np.nanmean(ious)) if not all(math.isnan(i) for i in ious) else float("nan")


def confusion(t, p, keep):
    keep = keep & (t != IGNORE)
    p = np.where(p == IGNORE, 0, p)
    return np.bincount(t[keep].astype(np.int64) * 256 + p[keep], minlength=256 * 256).reshape(256, 256)


def load(path):
    z = np.load(path)
    sem = z["semantics"].astype(np.int64)
    sem[sem == FREE] = 0
    return sem, {k: z[k] for k in z.files if k.startswith("mask")}


def save_prediction(path, sem):
    out = sem.astype(np.uint8).copy()
    out[out == 0] = FREE
    np.savez_compressed(path, semantics=out)


def close(a, b, what):
    if a is None or b is None or (isinstance(b, float) and math.isnan(b)):
        ok = (a is None) and (b is None or math.isnan(b))
    else:
        ok = abs(a - b) < 1e-9
    if not ok:
        sys.exit("MISMATCH %s: wildocc %r, numpy %r" % (what, a, b))


def main():
    wildocc, tmp = sys.argv[1], sys.argv[2]
    shutil.rmtree(tmp, ignore_errors=True)
    os.makedirs(tmp)
    subprocess.run([wildocc, "synth", "--out", os.path.join(tmp, "world"), "--seed", "5", "--scans", "3", "--window", "3",
                    "--image-every", "0", "-q"], check=True)
    source = os.path.join(tmp, "world", "00000", "wildocc_truth")
    truth_dir = os.path.join(tmp, "truth")  # beside no sequence: RayIoU from each scan's own origin
    shutil.copytree(source, truth_dir)
    stems = sorted(f[:-4] for f in os.listdir(truth_dir) if f.endswith(".npz"))
    truths = {s: load(os.path.join(truth_dir, s + ".npz")) for s in stems}
    rng = np.random.default_rng(3)
    makers = {
        "shifted": lambda t: np.roll(t, 1, axis=0),
        "thick": lambda t: np.where((t == 0) & (np.roll(t, -1, axis=2) != 0), np.roll(t, -1, axis=2), t),
        "dropped_relabelled": lambda t: np.where(rng.random(t.shape) < 0.15, 0, np.where(t == 3, 2, t)),
        "truth": lambda t: t.copy(),
        "empty": lambda t: np.zeros_like(t),
    }
    dirs = directions()
    for name, make in makers.items():
        pred_dir = os.path.join(tmp, "pred_" + name)
        os.makedirs(pred_dir)
        shutil.copy(os.path.join(truth_dir, "grid.yaml"), pred_dir)
        preds = {}
        for s in stems:
            preds[s] = make(truths[s][0].reshape(DIMS)).reshape(-1)
            save_prediction(os.path.join(pred_dir, s + ".npz"), preds[s].reshape(DIMS))
        report = os.path.join(tmp, name + ".json")
        subprocess.run([wildocc, "eval", "--gt", truth_dir, "--pred", pred_dir, "--mask", "all", "--rayiou", "--json", report, "-q"],
                       check=True, stdout=subprocess.DEVNULL)
        got = json.load(open(report))
        for key, masks in VARIANTS.items():
            inside = np.zeros((256, 256), dtype=np.int64)
            outside = np.zeros((256, 256), dtype=np.int64)
            for s in stems:
                t, m = truths[s][0].reshape(-1), truths[s][1]
                keep = np.ones(t.shape, dtype=bool)
                for mask in masks:
                    keep &= m[mask].reshape(-1) != 0
                inside += confusion(t, preds[s], keep)
                if masks:
                    outside += confusion(t, preds[s], ~keep)
            g, mi = voxel_figures(inside)
            entry = got["variants"][key]
            close(entry["iou"], g, name + " " + key + " iou")
            close(entry["miou"], mi, name + " " + key + " miou")
            if masks:
                g, mi = voxel_figures(outside)
                close(entry["outside"]["iou"], g, name + " " + key + " outside iou")
                close(entry["outside"]["miou"], mi, name + " " + key + " outside miou")
        counts = {"rays": 0, "truth": [0] * 256, "pred": [0] * 256, "agree": [[0] * 256 for _ in THRESHOLDS]}
        for s in stems:
            rayiou_counts(truths[s][0].reshape(DIMS), preds[s].reshape(DIMS), dirs, counts)
        overall, per = rayiou_figures(counts)
        r = got["rayiou"]
        if r["rays"] != counts["rays"]:
            sys.exit("MISMATCH %s rays: wildocc %d, numpy %d" % (name, r["rays"], counts["rays"]))
        close(r["rayiou"], overall, name + " rayiou")
        for n, key in enumerate(("1m", "2m", "4m")):
            close(r[key], per[n], name + " rayiou " + key)
        print("%-20s none mIoU %.4f  camera mIoU %.4f  RayIoU %.4f (%d rays): agree" %
              (name, got["variants"]["none"]["miou"], got["variants"]["camera"]["miou"], overall, counts["rays"]))
        if name == "truth" and abs(overall - 1.0) > 1e-12:
            sys.exit("the truth against itself: RayIoU %r, not 1" % overall)
        if name == "empty" and overall != 0.0:
            sys.exit("an empty prediction: RayIoU %r, not 0" % overall)
    print("all agree")


if __name__ == "__main__":
    main()
