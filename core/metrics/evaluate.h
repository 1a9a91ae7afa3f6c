#pragma once
// `wildocc eval`: scores a folder of predicted grids against a folder of truth
// grids, paired by file stem (the frame number), in any format the project reads.
#include <filesystem>
#include <optional>
#include <string>

#include "core/formats/occupancy_io.h"
#include "core/metrics/confusion.h"

namespace wildocc {

class Ontology;
class Progress;

struct EvalOptions {
  std::optional<OccupancyFormat> truth_format, prediction_format;  // empty: from the extension
  std::string mask;   // name of a truth mask (e.g. mask_lidar); empty: none
  // A split list (pt_test.lst: "SCAN_PATH LABEL_PATH" lines): only its frames
  // are scored. Empty: every paired file.
  std::filesystem::path split;
  GridSpec grid;
};

struct EvalResult {
  ConfusionMatrix matrix;
  size_t scans = 0;
  uint64_t voxels = 0;
};

// Throws DataError for a missing folder, a prediction without truth (or the
// reverse), a grid of the wrong size, or a requested mask the truth lacks.
EvalResult evaluate_folders(const std::filesystem::path& truth, const std::filesystem::path& prediction,
                            const EvalOptions& options, const Ontology& ontology, Progress& progress);

std::string format_eval_table(const EvalResult& result, const Ontology& ontology);
std::string eval_json(const EvalResult& result, const Ontology& ontology);
std::string eval_csv(const EvalResult& result, const Ontology& ontology);

}  // namespace wildocc
