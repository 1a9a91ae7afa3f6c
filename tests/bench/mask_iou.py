#!/usr/bin/python3
"""IoU of two folders' visibility masks, as sets of voxels (issue 36).

  mask_iou.py TRUTH_DIR GENERATED_DIR [--mask mask_lidar]

TRUTH_DIR holds the synthetic world's NNNNNN.npz (wildocc_truth), GENERATED_DIR
`wildocc generate`'s NNNNNN_masks.npz. Prints each scan's IoU, then the pooled
IoU over every scan (|A ∩ B| / |A ∪ B| summed over scans), the mean and the
lowest, and where the two differ: voxels only the truth has, only generate has.
"""
import argparse
import pathlib
import sys

import numpy as np


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("truth", type=pathlib.Path)
    parser.add_argument("generated", type=pathlib.Path)
    parser.add_argument("--mask", default="mask_lidar")
    parser.add_argument("--quiet", action="store_true", help="the summary line only")
    args = parser.parse_args()
    both = either = only_truth = only_generated = 0
    per_scan = []
    for generated in sorted(args.generated.glob("*_masks.npz")):
        stem = generated.name[: -len("_masks.npz")]
        truth_file = args.truth / (stem + ".npz")
        if not truth_file.exists():
            sys.exit(f"{truth_file}: missing")
        a = np.load(truth_file)[args.mask].astype(bool)
        b = np.load(generated)[args.mask].astype(bool)
        if a.shape != b.shape:
            sys.exit(f"{stem}: shapes {a.shape} and {b.shape}")
        n_both, n_either = int((a & b).sum()), int((a | b).sum())
        both += n_both
        either += n_either
        only_truth += int((a & ~b).sum())
        only_generated += int((~a & b).sum())
        iou = n_both / n_either if n_either else 1.0
        per_scan.append(iou)
        if not args.quiet:
            print(f"{stem}  truth {int(a.sum()):7d}  generated {int(b.sum()):7d}  IoU {iou:.4f}")
    if not per_scan:
        sys.exit(f"{args.generated}: no *_masks.npz")
    print(f"{len(per_scan)} scans: pooled IoU {both / either:.4f}, mean {np.mean(per_scan):.4f}, "
          f"lowest {min(per_scan):.4f}; only in the truth {only_truth / len(per_scan):.0f} voxels a scan, "
          f"only generated {only_generated / len(per_scan):.0f}")


if __name__ == "__main__":
    main()
