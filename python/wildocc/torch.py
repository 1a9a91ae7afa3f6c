"""wildocc.torch: OFFOcc's samples as a torch.utils.data.Dataset.

    from torch.utils.data import DataLoader
    from wildocc.torch import OccupancyDataset
    data = OccupancyDataset("Rellis-3D/00000", "labels/00000", sweeps=10)
    for batch in DataLoader(data, batch_size=2, num_workers=2):
        batch["lidar"]  # (B, 4, X, Y, Z) float32

Each item is what OFFOcc's C++ dataset (core/offocc/dataset.h) yields, as tensors: ``lidar``
(4, X, Y, Z) the sweeps voxelized, ``image`` (3, H, W), ``intrinsics`` (3, 3) and ``extrinsics``
(4, 4, LiDAR to camera) of the camera, ``frustum`` (D, Hf, Wf) the frustum-to-volume map,
``depth`` (Hf, Wf) the LiDAR depth target, ``target`` (X, Y, Z) uint8 labels (255 ignore),
``mask_lidar`` / ``mask_camera`` (X, Y, Z) uint8 where the labels folder has them, and ``index``.
"""

import os

import numpy as np
import torch
import torch.utils.data

from . import Samples, Sequence, read_masks


class OccupancyDataset(torch.utils.data.Dataset):
    """OFFOcc's samples of a sequence (or a dataset root with @split) and its labels folder.

    sequence: a sequence folder, or a dataset root (then labels is the folder of generate ROOT --out).
    labels:   the labels folder (generate's output); None for inference samples without a target.
    split:    a split name (train, val, test) or a .lst file, or None for every scan.
    sweeps:   LiDAR sweeps aggregated into the input (10 in the paper).
    image:    False leaves the image (and its camera) out of each item.
    temporal: also the previous frames (OFFOcc's temporal fusion): items get "previous" and "warp".
    """

    def __init__(self, sequence, labels=None, split=None, sweeps=10, image=True, temporal=False, config="tiny"):
        source = os.fspath(sequence)
        if split is not None:
            source += "@" + str(split)
        if labels is not None:
            source += ":" + os.fspath(labels)
        self.samples = Samples(source, sweeps=sweeps, temporal=temporal, config=config)
        self.image = image
        self.temporal = temporal
        self._cameras = {}  # per sequence folder: its intrinsics and extrinsics
        self.shapes = self.samples.shapes

    def __len__(self):
        return len(self.samples)

    def _camera(self, folder):
        if folder not in self._cameras:
            calibration = Sequence(folder).calibration()
            self._cameras[folder] = (torch.from_numpy(calibration["intrinsics"]).float(),
                                     torch.from_numpy(calibration["lidar_to_camera"]).float())
        return self._cameras[folder]

    def __getitem__(self, index):
        s = self.samples[index]
        item = {"lidar": torch.from_numpy(s["lidar"]), "frustum": torch.from_numpy(s["frustum"]),
                "depth": torch.from_numpy(s["depth"]), "index": index}
        if self.image:
            item["image"] = torch.from_numpy(s["image"])
            item["intrinsics"], item["extrinsics"] = self._camera(s["sequence"])
        if s["labels"] is not None:
            item["target"] = torch.from_numpy(s["labels"])
            masks = read_masks(os.path.join(s["labels_folder"], "%06d.npy" % s["frame"]))
            for name in ("mask_lidar", "mask_camera"):
                if name in masks:
                    item[name] = torch.from_numpy(np.ascontiguousarray(masks[name]))
        if self.temporal:
            item["previous_lidar"] = torch.stack([torch.from_numpy(p["lidar"]) for p in s["previous"]])
            item["warp"] = torch.stack([torch.from_numpy(w) for w in s["warp"]])
        return item
