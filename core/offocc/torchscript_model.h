#pragma once
// Any occupancy model trained in PyTorch and exported with TorchScript runs
// in the engine, given this contract (docs/offocc.md has a worked example):
//   forward(lidar: Tensor[1, 4, X, Y, Z] float32, image: Tensor[1, 3, H, W] float32) -> Tensor[1, K, X, Y, Z]
//   lidar: the 10-sweep voxelization of OffoccSample (occupied, mean intensity, mean height in voxel,
//          log(1+count)/3) in the scan's ego frame (docs/conventions.md), X·Y·Z = the grid (100×100×40);
//   image: RGB, ImageNet-normalized, resized to H×W;
//   output: logits over K ≥ 2 classes with WildOcc ids (0 empty, 1–8 the classes); argmax is the label.
// H, W and the sweep count come from MODEL.json beside MODEL.pt: {"image_height":…, "image_width":…, "sweeps":…}.
#include <filesystem>

#include "core/offocc/dataset.h"
#include "core/offocc/offocc_engine.h"

namespace wildocc {

InferReport infer_torchscript(const std::filesystem::path& model, const DataSource& source, const std::filesystem::path& out,
                              Progress& progress, int threads = 0);

}  // namespace wildocc
