#pragma once
// OFFOcc's samples from sequences and their generated ground truth, as plain
// arrays (no torch here): the current frame's 10 LiDAR sweeps voxelized, its
// image, the LSS frustum → voxel map, the densified LiDAR depth target, the k
// previous frames with the warp into the current frame, and the labels.
// Shapes and frames: docs/offocc.md.
#include <cstdint>
#include <filesystem>
#include <set>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/formats/labels_folder.h"
#include "core/formats/occupancy_io.h"
#include "core/grid/grid_spec.h"
#include "core/rellis/sequence.h"
#include "core/offocc/offocc_config.h"

namespace wildocc {

class Sequence;

struct FrameArrays {
  std::vector<float> lidar;                              // 4·X·Y·Z
  std::vector<float> image;                              // 3·H·W
  std::shared_ptr<const std::vector<int64_t>> frustum;   // D·Hf·Wf, shared by a sequence's frames
  std::vector<float> depth;                              // Hf·Wf, metres, 0 unknown
};

struct OffoccSample {
  FrameArrays current;
  std::vector<FrameArrays> previous;          // nearest first
  std::vector<std::vector<int64_t>> warp;     // per previous frame, V entries
  std::vector<uint8_t> labels;                // X·Y·Z, 255 ignore; empty without ground truth
  size_t sequence = 0, scan = 0;
};

// A sequence and, for training and evaluation, its labels folder.
struct DataSource {
  std::filesystem::path sequence;
  std::optional<std::filesystem::path> labels;
  std::optional<std::set<uint32_t>> frames;  // a split's frames; empty: every scan
  OccupancyFormat labels_format = OccupancyFormat::WildOcc;  // as the labels folder's grid.yaml records
  // INPUT[:LABELS] with INPUT a sequence or a dataset root, either [@split]
  // (Rellis-3D@pt_train.lst:OUT, SEQ@train:LABELS; the older SEQ:LABELS@train
  // too). A root gives one source per selected sequence, its labels in
  // LABELS/<seq>/ (the layout of `generate ROOT --out LABELS`).
  static std::vector<DataSource> parse_all(const std::string& text, const SequenceOpenOptions& options = {});
  // The same for one sequence; throws Error when the text selects several.
  static DataSource parse(const std::string& text);
  SequenceOpenOptions open_options;
  std::string name;        // the sequence folder's name
  bool from_root = false;  // selected from a dataset root: outputs go to OUT/<name>/
};

// The model's grid: the labels folder's, except that published wildocc-v1
// labels are read into the paper's grid (the same voxels, in the ego frame);
// of several sources, the first with labels; the paper's grid without any.
GridSpec model_grid_of_labels(const std::filesystem::path& labels);
GridSpec model_grid_of(const std::vector<DataSource>& sources);

class OffoccDataset {
 public:
  // Each labels folder is read on the grid its grid.yaml records, moved into
  // `grid` (the model's) when the two are aligned; throws DataError naming
  // the folder's grid.yaml, with both grids, when they are not (issue 35).
  OffoccDataset(const std::vector<DataSource>& sources, const OffoccConfig& config, const GridSpec& grid);
  ~OffoccDataset();
  size_t size() const { return items_.size(); }
  // Reads and builds sample `i` (thread-safe: const).
  OffoccSample get(size_t i, bool with_previous) const;
  const Sequence& sequence_of(size_t i) const;
  // Sample i's LiDAR input alone (4·X·Y·Z, as FrameArrays::lidar), and its
  // labels (X·Y·Z; empty without a labels folder): what the baselines need.
  std::vector<float> lidar_input(size_t i) const;
  std::vector<uint8_t> labels_of(size_t i) const;
  // Sample i's depth target alone (Hf·Wf metres, 0 unknown; as FrameArrays::depth).
  std::vector<float> depth_target_of(size_t i) const;
  size_t scan_of(size_t i) const { return items_[i].second; }
  // Voxel counts per class over (at most `scans`) samples' labels.
  std::vector<double> class_frequency(size_t scans) const;

 private:
  FrameArrays frame(size_t source, size_t scan) const;
  std::vector<float> lidar_voxels(size_t source, size_t scan) const;
  std::vector<float> depth_target(size_t source, size_t scan) const;
  std::vector<int64_t> warp(size_t source, size_t current, size_t previous) const;
  OffoccConfig config_;
  GridSpec grid_, volume_;
  std::vector<std::unique_ptr<Sequence>> sequences_;
  std::vector<DataSource> sources_;
  std::vector<std::optional<FolderGridReader>> labels_readers_;  // per source: its labels into grid_
  std::vector<std::shared_ptr<const std::vector<int64_t>>> frustums_;
  std::vector<std::pair<size_t, size_t>> items_;  // (source, scan)
};

// The LSS frustum for a sequence's camera: for each depth bin and feature
// pixel, the volume voxel (index into `volume`, C order) or −1.
std::vector<int64_t> frustum_voxels(const Sequence& sequence, const OffoccConfig& config, const GridSpec& volume);

// Morphological depth completion (Ku et al. 2018) of a sparse depth map
// (0 = unknown), in place; rows × cols.
void complete_depth(std::vector<float>& depth, int rows, int cols, double max_depth);

}  // namespace wildocc
