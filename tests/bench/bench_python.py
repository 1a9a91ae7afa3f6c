#!/usr/bin/env python3
"""The Python module's figures (docs/python.md): `import wildocc` time (fresh processes), and a grid
read by wildocc.read_labels against numpy's np.load + a dense fill of the same .npy.

  PYTHONPATH=build/python /usr/bin/python3 tests/bench/bench_python.py LABELS_DIR [RUNS]
"""
import os
import statistics
import subprocess
import sys
import time

import numpy as np


def import_seconds(runs):
    code = "import time; t = time.perf_counter(); import wildocc; print(time.perf_counter() - t)"
    return [float(subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True).stdout)
            for _ in range(runs)]


def numpy_read(path):
    rows = np.load(path)
    grid = np.zeros((100, 100, 40), np.uint8)
    labels = rows[:, 3]
    grid[rows[:, 0], rows[:, 1], rows[:, 2]] = np.where(labels == 0, 255, labels)
    return grid


def per_read(read, files, runs):
    times = []
    for _ in range(runs):
        t = time.perf_counter()
        for f in files:
            read(f)
        times.append((time.perf_counter() - t) / len(files))
    return times


def main():
    labels, runs = sys.argv[1], int(sys.argv[2]) if len(sys.argv) > 2 else 5
    import wildocc
    files = sorted(os.path.join(labels, f) for f in os.listdir(labels) if f[:6].isdigit() and f.endswith(".npy") and "." not in f[:-4])
    assert np.array_equal(wildocc.read_labels(files[0]), numpy_read(files[0]))
    imports = import_seconds(runs)
    print("import wildocc: median %.3f s (min %.3f, %d fresh processes)" % (statistics.median(imports), min(imports), runs))
    ours = per_read(wildocc.read_labels, files, runs)
    theirs = per_read(numpy_read, files, runs)
    print("read a grid (%d files): wildocc.read_labels %.2f ms, np.load + dense fill %.2f ms (medians of %d)"
          % (len(files), 1e3 * statistics.median(ours), 1e3 * statistics.median(theirs), runs))


if __name__ == "__main__":
    main()
