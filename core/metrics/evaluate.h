#pragma once
// `wildocc eval`: scores a folder of predicted grids against a folder of truth
// grids, paired by file stem (the frame number), in any format the project reads.
#include <filesystem>
#include <map>
#include <optional>
#include <utility>
#include <vector>
#include <string>

#include "core/formats/occupancy_io.h"
#include "core/metrics/confusion.h"
#include "core/metrics/error_causes.h"
#include "core/metrics/ray_iou.h"

namespace wildocc {

class Ontology;
class Progress;

// One way of choosing the voxels scored (docs/evaluation.md): every voxel,
// or those where each of the truth's masks named is 1.
struct EvalVariant {
  std::string key;                 // none, lidar, camera, lidar_and_camera, or a mask's own name
  std::vector<std::string> masks;  // empty: every voxel
};
// "all": none, lidar, camera and lidar_and_camera; else a comma list of
// none, mask_lidar (lidar), mask_camera (camera), lidar_and_camera (both) or
// any other mask's name (mask_lidar_hits, occluded). Throws Error on an
// empty name or a repeated one.
std::vector<EvalVariant> parse_eval_variants(const std::string& list);

struct EvalOptions {
  std::optional<OccupancyFormat> truth_format, prediction_format;  // empty: from the extension
  std::string mask;   // name of a truth mask (e.g. mask_lidar); empty: none
  // Several variants in one pass (--mask all): each scan read once, scored
  // for each. A variant whose mask some truth scan lacks is reported absent
  // (never scored as all ones); `mask` alone instead refuses such a scan.
  std::vector<EvalVariant> variants;
  // RayIoU (ray_iou.h) beside the voxel metrics, with origins from
  // `sequence` (its poses), else the sequence found beside the truth
  // (SEQ/wildocc_truth/ in SEQ, or the manifest.json of generate's folder),
  // else the scan's own sensor origin only (and the result says so).
  bool rayiou = false;
  std::optional<std::filesystem::path> sequence;
  bool per_scan = false;  // one row of figures per scan (EvalResult::rows)
  // A split list (pt_test.lst: "SCAN_PATH LABEL_PATH" lines): only its frames
  // are scored. Empty: every paired file.
  std::filesystem::path split;
  // Every frame a split names must have a truth grid and a prediction: a
  // missing one is an error listing them (a subset scored silently reads as a
  // result on the whole split). Set: those frames are left out and counted.
  bool allow_missing = false;
  // Empty: every pair is read on the grid the truth's grid.yaml records,
  // else the prediction's, else the paper grid; a pair whose grid.yaml files
  // record two different grids is refused. Set (--grid): the grid of folders
  // without a record; a folder whose grid.yaml records another is refused
  // (its files lie on the recorded one). A wildocc-v1 folder records its own
  // preset and reads into any aligned grid, so it leaves the choice to the
  // other folder (or to --grid) and never contradicts it.
  std::optional<GridSpec> grid;
  // Attribute every wrong voxel to a cause (error_causes.h); needs the
  // truth's mask_lidar, which the synthetic world's truth carries.
  bool causes = false;
};

// A variant's sums: inside its mask, and outside it (how much of a score
// comes from space nobody observed).
struct VariantResult {
  EvalVariant variant;
  ConfusionMatrix inside, outside;
  size_t scans_without_mask = 0;  // truth scans lacking one of its masks: then absent
  std::string missing_mask;       // the first mask found missing
  bool absent() const { return scans_without_mask > 0; }
  void merge(const VariantResult& other);
};

// One scan's figures (--per-scan), in the order of EvalResult::variants (or
// the single mask's).
struct ScanRow {
  std::string sequence, stem;
  struct Figures {
    double iou = 0, miou = 0;
    uint64_t voxels = 0;
  };
  std::vector<Figures> variants;
  double rayiou = 0;
  uint64_t truth_occupied = 0, predicted_occupied = 0;
};

struct EvalResult {
  ConfusionMatrix matrix;
  ConfusionMatrix outside;   // with EvalOptions::mask: the voxels outside it
  bool has_outside = false;
  std::vector<VariantResult> variants;  // EvalOptions::variants, in their order
  RayIouCounts rays;                    // EvalOptions::rayiou
  bool has_rayiou = false;
  std::string rayiou_origins;           // where the query rays came from
  std::vector<ScanRow> rows;            // EvalOptions::per_scan, in stem order
  ErrorCauseTable causes;  // filled with EvalOptions::causes
  size_t scans = 0;
  uint64_t voxels = 0;
  size_t split_frames_missing = 0;  // frames of the split without a truth or a prediction (allow_missing)
};

// Throws DataError for a missing folder, a prediction without truth (or the
// reverse), a grid of the wrong size, or a requested mask the truth lacks
// (mask_lidar for the causes).
EvalResult evaluate_folders(const std::filesystem::path& truth, const std::filesystem::path& prediction,
                            const EvalOptions& options, const Ontology& ontology, Progress& progress);

// Grids in memory (the Python module's arrays), paired by position, all on
// `grid`; scored as evaluate_folders scores files. A truth grid's masks are
// its own (OccupancyGrid::set_mask). RayIoU's origins: each scan's own
// sensor origin (no poses). Rows are named by position ("0", "1", ...).
// Throws Error for lists of two lengths or a grid of another shape.
EvalResult evaluate_grids(const std::vector<OccupancyGrid>& truth, const std::vector<OccupancyGrid>& pred,
                          const EvalOptions& options, const GridSpec& grid, const Ontology& ontology);

// Dataset-wide: `truth` and `prediction` may each be one folder of grids or a
// dataset's folders, one per sequence: OUT/<seq>/ of `generate ROOT`, or a
// root whose <seq>/wildocc_truth/ holds the truth. Sequences are paired by
// name and frames by stem; the split list (if any) selects per sequence.
// Each folder is read in the format its grid.yaml records unless the option
// names one.
struct DatasetEvalResult {
  std::vector<std::pair<std::string, EvalResult>> sequences;  // name → result; one entry "" for plain folders
  EvalResult overall;
  bool per_sequence() const { return sequences.size() != 1 || !sequences.front().first.empty(); }
};
DatasetEvalResult evaluate_dataset(const std::filesystem::path& truth, const std::filesystem::path& prediction,
                                   const EvalOptions& options, const Ontology& ontology, Progress& progress);
// The grid folders of a path: {"": dir} when it holds grids itself, else one
// per sequence sub-folder (<seq>/ or <seq>/wildocc_truth/). Throws DataError
// when there are none.
std::map<std::string, std::filesystem::path> sequence_grid_folders(const std::filesystem::path& dir);

std::string format_eval_table(const EvalResult& result, const Ontology& ontology);
std::string format_dataset_eval_table(const DatasetEvalResult& result, const Ontology& ontology);
std::string dataset_eval_json(const DatasetEvalResult& result, const Ontology& ontology);
std::string eval_json(const EvalResult& result, const Ontology& ontology);
std::string eval_csv(const EvalResult& result, const Ontology& ontology);
// --per-scan: a header and one line per scan (stem; each variant's IoU, mIoU
// and voxels scored; RayIoU; the truth's and the prediction's occupied voxels).
std::string per_scan_csv(const EvalResult& result);

}  // namespace wildocc
