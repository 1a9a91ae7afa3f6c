#pragma once
// Training, inference and checkpoints of OFFOcc (paper §IV) — the API the CLI
// and the studio call. No torch in this header.
//   CKPT/model.pt            the module's parameters and buffers (torch::save)
//   CKPT/optimizer.pt        AdamW's state, for --resume
//   CKPT/checkpoint.json     config, modality, epoch, best val mIoU, the digests of the two
//                            above: the three are replaced as one set (checkpoint_set.h)
//   OUT/log.csv, OUT/curves.png   per-epoch losses and val IoU / mIoU
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/offocc/dataset.h"
#include "core/offocc/offocc_config.h"

namespace wildocc {

class Progress;
class OccupancyGrid;

std::string modality_name(int modality);  // 0 lidar, 1 camera, 2 fusion
int parse_modality(const std::string& name);

struct TrainOptions {
  OffoccConfig config;
  int modality = 0;
  std::vector<DataSource> train, val;
  std::filesystem::path out;
  std::optional<std::filesystem::path> teacher;  // a LiDAR checkpoint: distillation target (camera), LiDAR weights (fusion)
  std::optional<std::filesystem::path> camera;   // a camera checkpoint: camera weights (fusion)
  std::optional<std::filesystem::path> init;     // any checkpoint: its parameters initialise the matching ones (user weights)
  bool distill = true;                           // camera: use the teacher's volume (λ · cosine)
  // camera: after each epoch the decision bias is chosen again, on training
  // scans, as the prior's threshold was (calibrate_decision_bias); false
  // keeps the prior's threshold throughout.
  bool calibrate = true;
  bool resume = false;
  int threads = 0;                               // 0: all cores
  size_t max_train_scans = 0, max_val_scans = 0;  // 0: all
  unsigned seed = 1;
};

struct EpochLog {
  int epoch = 0;
  double loss = 0, ce = 0, lovasz = 0, depth = 0, distill = 0;
  double val_iou = 0, val_miou = 0;
  double seconds = 0;
  double val_loss = 0;   // held-out cross-entropy (HeldOutScores::loss)
  double val_depth = 0;  // held-out depth term (HeldOutScores::depth_loss), camera and fusion
};

// A model on data it was not trained on: `wildocc eval`'s geometry IoU and
// mIoU, the mean unweighted cross-entropy per labelled voxel, and (camera,
// fusion) the depth term: whether the depth learned carries over.
struct HeldOutScores {
  double loss = 0, iou = 0, miou = 0, depth_loss = 0;
  size_t scans = 0;
};

struct TrainReport {
  HeldOutScores initial_val;  // the untrained model on the val set (scans 0: no val set, or resumed)
  std::vector<EpochLog> epochs;
  std::filesystem::path checkpoint;
  int rank = 0, world = 1;           // this process in a multi-process run (distributed.h)
  uint64_t parameter_checksum = 0;   // of the final weights: equal on every rank
};

// Under RANK / WORLD_SIZE (or srun's SLURM_PROCID / SLURM_NTASKS) with
// MASTER_ADDR / MASTER_PORT, the processes form one Gloo group: each takes its
// slice of every batch of config.batch scans per rank (the scan order is the
// same on all), the gradients are averaged, and only rank 0 validates, writes
// the checkpoint and the log. N ranks of batch B step like one process of N·B.

TrainReport train_offocc(const TrainOptions& options, Progress& progress);

struct InferReport {
  size_t scans = 0;
  double mean_ms = 0, peak_rss_gb = 0;
};

// Predicts every scan of `source` (its split if given) into OUT/NNNNNN.npy
// (WildOcc rows, the ground truth's format).
InferReport infer_offocc(const std::filesystem::path& checkpoint, const DataSource& source, const std::filesystem::path& out,
                         Progress& progress, int threads = 0);

// Writes item `item`'s predicted labels (grid.voxel_count() bytes, C order) as
// OUT/NNNNNN.npy, the ground truth's format; shared by both inference paths.
void write_prediction(const std::filesystem::path& out, const OffoccDataset& data, size_t item, const GridSpec& grid,
                      const uint8_t* labels);

// A checkpoint's held-out scores on `data` (labelled sources; every
// max_scans-th scan when max_scans > 0).
HeldOutScores score_offocc(const std::filesystem::path& checkpoint, const std::vector<DataSource>& data, Progress& progress,
                           size_t max_scans = 0, int threads = 0);

// One scan's prediction, for the studio.
OccupancyGrid predict_scan(const std::filesystem::path& checkpoint, const std::filesystem::path& sequence, size_t scan,
                           int threads = 0);

}  // namespace wildocc
