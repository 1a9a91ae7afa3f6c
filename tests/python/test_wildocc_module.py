"""The `wildocc` Python module (issue 40) against the CLI and numpy, on a small synthetic world.

Run by CTest (test_python_module) as
    PYTHONPATH=build/python WILDOCC_CLI=build/app/cli/wildocc python3 -m pytest tests/python/test_wildocc_module.py
A grid read by read_labels equals numpy's reading of the same .npy; evaluate equals
`wildocc eval --json` on the same folders; generate from Python writes the CLI's bytes; the
dataset's first item has the documented shapes and loads in a DataLoader with 2 workers.
"""
import json
import os
import shutil
import subprocess
import sys

import numpy as np
import pytest

import wildocc

CLI = os.environ["WILDOCC_CLI"]
SCANS = 4
FAST = ["--depth-ground", "7", "--depth-non-ground", "8"]  # a small world: coarse and quick


def cli(*args):
    subprocess.run([CLI, *args, "--quiet"] if args[0] in ("generate", "eval") else [CLI, *args], check=True,
                   stdout=subprocess.DEVNULL)


@pytest.fixture(scope="session")
def world(tmp_path_factory):
    root = tmp_path_factory.mktemp("world")
    cli("synth", "--out", str(root), "--scans", str(SCANS), "--image-size", "240x150", "--seed", "3")
    (seq,) = [p for p in root.iterdir() if p.is_dir()]
    labels = root / "labels"
    cli("generate", str(seq), "--out", str(labels), *FAST)
    return {"root": root, "seq": seq, "labels": labels, "truth": seq / "wildocc_truth"}


def dense_from_rows(path, dims=(100, 100, 40)):
    """numpy's own reading of a wildocc .npy: int64 rows [i, j, k, label], 0 meaning noise (255)."""
    rows = np.load(path)
    grid = np.zeros(dims, np.uint8)
    labels = rows[:, 3].astype(np.int64)
    grid[rows[:, 0], rows[:, 1], rows[:, 2]] = np.where(labels == 0, 255, labels).astype(np.uint8)
    return grid


def files_of(folder):
    return sorted(p.relative_to(folder) for p in folder.rglob("*") if p.is_file())


def test_import_loads_neither_torch_qt_nor_vtk():
    # Nor Open3D (which links VTK) nor PCL: the Poisson plugin is loaded at the first generate.
    code = ("import sys, wildocc; maps = open('/proc/self/maps').read(); "
            "bad = [n for n in ('libtorch', 'libc10', 'libQt5', 'libvtk', 'libOpen3D', 'libpcl') if n in maps]; "
            "print(bad, 'torch' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True).stdout.strip()
    assert out == "[] False", out


def test_every_function_has_a_docstring():
    for name in wildocc.__all__:
        assert (getattr(wildocc, name).__doc__ or "").strip(), name
    assert "read_labels" in wildocc.__doc__


def test_read_labels_equals_numpy(world):
    for stem in ("000000", "000003"):
        path = world["labels"] / (stem + ".npy")
        grid = wildocc.read_labels(str(path))
        assert grid.dtype == np.uint8 and grid.shape == (100, 100, 40)
        assert np.array_equal(grid, dense_from_rows(path))
        assert (grid > 0).sum() > 1000


def test_read_masks_equals_numpy(world):
    path = world["labels"] / "000001.npy"
    masks = wildocc.read_masks(str(path))
    with np.load(world["labels"] / "000001_masks.npz") as direct:
        assert set(masks) == set(direct.files) and "mask_lidar" in masks
        for name in masks:
            assert masks[name].shape == (100, 100, 40)
            assert np.array_equal(masks[name], direct[name])


def test_write_labels_round_trips_atomically(world, tmp_path):
    grid = wildocc.read_labels(str(world["labels"] / "000002.npy"))
    target = tmp_path / "000002.npy"
    wildocc.write_labels(str(target), grid, masks={"mask_lidar": (grid > 0).astype(np.uint8)})
    assert np.array_equal(wildocc.read_labels(str(target)), grid)
    assert np.array_equal(wildocc.read_masks(str(target))["mask_lidar"], (grid > 0).astype(np.uint8))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["000002.npy", "000002_masks.npz"]  # no temporary left
    for fmt in ("semantickitti", "nuscenes"):
        out = tmp_path / fmt
        out.mkdir()
        name = "000002.bin" if fmt == "semantickitti" else "000002.npy"
        wildocc.write_labels(str(out / name), grid, format=fmt)
        assert np.array_equal(wildocc.read_labels(str(out / name), format=fmt), grid)


def test_bad_input_raises_the_clis_message():
    with pytest.raises(wildocc.DataError, match="no-such.npy"):
        wildocc.read_labels("/no/such/folder/no-such.npy")
    assert issubclass(wildocc.DataError, wildocc.Error) and issubclass(wildocc.Error, RuntimeError)
    with pytest.raises(ValueError, match="shape"):
        wildocc.write_labels("/tmp/x.npy", np.zeros((3, 3, 3), np.uint8))
    with pytest.raises(wildocc.Error, match="format"):
        wildocc.read_labels("/tmp/x.npy", format="no-such-format")


def test_evaluate_folders_prints_what_eval_json_prints(world, tmp_path):
    report = tmp_path / "eval.json"
    for mask in (None, "all"):
        args = ["eval", "--gt", str(world["truth"]), "--pred", str(world["labels"]), "--json", str(report)]
        cli(*(args + (["--mask", mask] if mask else [])))
        assert wildocc.evaluate(str(world["truth"]), str(world["labels"]), mask=mask) == json.loads(report.read_text())


def test_evaluate_arrays_equals_evaluate_folders(world):
    stems = ["%06d" % n for n in range(SCANS)]
    truth = [wildocc.read_labels(str(world["truth"] / (s + ".npz"))) for s in stems]  # Occ3D-style, masks inside
    pred = [wildocc.read_labels(str(world["labels"] / (s + ".npy"))) for s in stems]
    folders = wildocc.evaluate(str(world["truth"]), str(world["labels"]))
    arrays = wildocc.evaluate(truth, pred)
    assert arrays["miou"] == pytest.approx(folders["miou"], abs=1e-12)
    assert arrays["geometry_iou"] == pytest.approx(folders["geometry_iou"], abs=1e-12)
    assert wildocc.evaluate(truth[0], truth[0])["miou"] == pytest.approx(1.0)
    # A mask given as an array scores only its voxels: the same as the folder's mask_lidar.
    masks = [wildocc.read_masks(str(world["truth"] / (s + ".npz")))["mask_lidar"] for s in stems]
    masked = wildocc.evaluate(truth, pred, mask=masks)
    assert masked["miou"] == pytest.approx(wildocc.evaluate(str(world["truth"]), str(world["labels"]),
                                                            mask="mask_lidar")["miou"], abs=1e-12)


def test_generate_writes_the_clis_bytes(world, tmp_path):
    out = tmp_path / "from-python"
    calls = []
    report = wildocc.generate(str(world["seq"]), str(out), depth_ground=7, depth_non_ground=8,
                              progress=lambda label, done, total: calls.append((label, done, total)))
    assert report["scans_written"] == SCANS and calls
    assert files_of(out) == files_of(world["labels"])
    for name in files_of(out):
        if name.name in ("manifest.json", "lock"):  # they name the run's time, and who held the folder
            continue
        assert (out / name).read_bytes() == (world["labels"] / name).read_bytes(), name
    with pytest.raises(wildocc.Error, match="no config key"):
        wildocc.generate(str(world["seq"]), str(tmp_path / "x"), no_such_key=1)


def test_a_raising_progress_cancels_cleanly_and_a_rerun_finishes(world, tmp_path):
    out = tmp_path / "cancelled"

    def interrupt(label, done, total):
        if done > 0:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        wildocc.generate(str(world["seq"]), str(out), depth_ground=7, depth_non_ground=8, progress=interrupt)
    assert not [p for p in out.rglob("*") if ".tmp" in p.name]  # nothing half-written
    wildocc.generate(str(world["seq"]), str(out), depth_ground=7, depth_non_ground=8)
    assert (out / "000003.npy").read_bytes() == (world["labels"] / "000003.npy").read_bytes()


def test_sequence_scans_equal_the_files(world):
    seq = wildocc.Sequence(str(world["seq"]))
    assert len(seq) == SCANS and seq.names == ["%06d" % n for n in range(SCANS)]
    scan = seq.scan(1)
    raw = np.fromfile(world["seq"] / "os1_cloud_node_kitti_bin" / "000001.bin", np.float32).reshape(-1, 4)
    kept = np.any(raw[:, :3] != 0, axis=1)
    assert scan["points"].dtype == np.float32 and np.array_equal(scan["points"], raw[kept])
    labels = np.fromfile(world["seq"] / "os1_cloud_node_semantickitti_label_id" / "000001.label", np.uint32)
    assert np.array_equal(scan["labels"], (labels[kept] & 0xFFFF).astype(np.uint16))
    poses = np.loadtxt(world["seq"] / "poses.txt").reshape(-1, 3, 4)
    assert np.allclose(scan["pose"][:3], poses[1]) and np.allclose(scan["pose"][3], [0, 0, 0, 1])
    calibration = seq.calibration()
    assert calibration["intrinsics"].shape == (3, 3) and calibration["lidar_to_camera"].shape == (4, 4)
    with pytest.raises(IndexError):
        seq.scan(SCANS)


def test_vote_takes_the_nearest_points_class():
    # Two clusters of points at voxels (10, 50, 5) and (20, 50, 5) of the paper grid (0.2 m from
    # (0, -10, -2)), raw ids 3 (grass) and 4 (tree): occupancy classes 1 and 2.
    spec_min, size = np.array([0.0, -10.0, -2.0]), 0.2
    centre = lambda i, j, k: spec_min + size * (np.array([i, j, k]) + 0.5)
    a, b = centre(10, 50, 5), centre(20, 50, 5)
    rng = np.random.default_rng(0)
    points = np.vstack([a + rng.normal(0, 0.05, (20, 3)), b + rng.normal(0, 0.05, (20, 3))]).astype(np.float32)
    labels = np.array([3] * 20 + [4] * 20, np.uint16)
    index = lambda i, j, k: (i * 100 + j) * 40 + k
    grid = wildocc.vote(points, labels, np.array([index(10, 50, 5), index(20, 50, 5)]), grid="paper", k=5)
    assert grid[10, 50, 5] == 1 and grid[20, 50, 5] == 2
    assert (grid > 0).sum() == 2


def test_the_torch_dataset_loads_in_a_dataloader_with_two_workers(world):
    torch = pytest.importorskip("torch")
    from torch.utils.data import DataLoader

    from wildocc.torch import OccupancyDataset

    data = OccupancyDataset(str(world["seq"]), str(world["labels"]), sweeps=3)
    assert len(data) == SCANS
    item = data[0]
    assert tuple(item["lidar"].shape) == data.shapes["lidar"] and item["lidar"].dtype == torch.float32
    assert tuple(item["image"].shape) == data.shapes["image"]
    assert tuple(item["target"].shape) == (100, 100, 40) and item["target"].dtype == torch.uint8
    assert torch.equal(item["target"], torch.from_numpy(wildocc.read_labels(str(world["labels"] / "000000.npy"))))
    assert tuple(item["mask_lidar"].shape) == (100, 100, 40)
    assert tuple(item["intrinsics"].shape) == (3, 3) and tuple(item["extrinsics"].shape) == (4, 4)
    batches = list(DataLoader(data, batch_size=2, num_workers=2))
    assert len(batches) == 2 and tuple(batches[0]["lidar"].shape) == (2,) + data.shapes["lidar"]
