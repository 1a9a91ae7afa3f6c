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

namespace wildocc {

class Ontology;
class Progress;

struct EvalOptions {
  std::optional<OccupancyFormat> truth_format, prediction_format;  // empty: from the extension
  std::string mask;   // name of a truth mask (e.g. mask_lidar); empty: none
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

struct EvalResult {
  ConfusionMatrix matrix;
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

}  // namespace wildocc
