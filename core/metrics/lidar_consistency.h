#pragma once
// Quality without a truth (`wildocc eval --lidar SEQ --pred LABELS`,
// docs/ground-truth-pipeline.md, "Quality without a truth"): a labels folder
// scored against the sequence's own LiDAR, window by window as generate cut
// the sequence.
//   surface recall   of the window's returns inside a scan's grid, the share
//                    whose voxel or one of its 6 face neighbours is occupied;
//   free violation   of the occupied voxels, the share that rays of the window
//                    passed through (mask_lidar) while no return of the
//                    window lies in the voxel or its 26 neighbours: matter
//                    where the LiDAR saw free space;
//   depth agreement  each scan's own sweep rendered through its grid: of the
//                    rays whose return lies in the grid, the share whose first
//                    occupied voxel (where the ray enters it) lies within 1 m
//                    before or after the return (RayIoU's tightest threshold);
//                    the others met matter early or none (a hole);
//   score            the depth agreement, in [0, 1], higher is better. Not the
//                    recall and the violation: on the synthetic world the
//                    recall is 1.0000 for every setting (generate occupies the
//                    voxels holding its points, and every return lies next
//                    to some) and the violation ranked the settings worse
//                    (docs/ground-truth-pipeline.md, "Quality without a truth").
// A return is every record with a return, less the self box (as the
// aggregation drops it) and the dynamic classes (the ground truth leaves
// moving things out; their rays still count as seen free space). Returns are
// taken at 5 cm cells (their centres), each counted as many times as it
// holds returns. With held-out scans (generate --hold-out-every N), only those
// scans' returns and rays are used: what the pipeline never saw.
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/formats/occupancy_io.h"

namespace wildocc {

class Sequence;
class Progress;
class Ontology;

struct LidarCounts {
  double returns = 0, recalled = 0;       // returns in a grid; those at an occupied voxel or face neighbour
  double recalled_in_voxel = 0;           // those whose own voxel is occupied
  double occupied = 0, violating = 0;     // occupied voxels; those seen free with no return near
  // The scan's own sweep rendered through its grid: rays ending in the grid;
  // those meeting occupancy more than kDepthTolerance before their return;
  // those meeting none up to that far past it.
  double rendered = 0, early = 0, missed = 0;
  double agreeing_class = 0;  // met within kDepthTolerance at a voxel of the return's own class (unlabelled: any)
  double recall() const { return returns > 0 ? recalled / returns : 0.0; }
  double recall_in_voxel() const { return returns > 0 ? recalled_in_voxel / returns : 0.0; }
  double free_violation() const { return occupied > 0 ? violating / occupied : 0.0; }
  double depth_agreement() const { return rendered > 0 ? (rendered - early - missed) / rendered : 0.0; }
  double class_agreement() const { return rendered > 0 ? agreeing_class / rendered : 0.0; }
  void add(const LidarCounts& o) {
    returns += o.returns, recalled += o.recalled, recalled_in_voxel += o.recalled_in_voxel, occupied += o.occupied, violating += o.violating;
    rendered += o.rendered, early += o.early, missed += o.missed, agreeing_class += o.agreeing_class;
  }
};

inline constexpr double kDepthTolerance = 1.0;  // metres, RayIoU's tightest threshold

struct LidarConsistency {
  LidarCounts all;
  // Occupancy id → counts: the returns by their own class (255: unlabelled),
  // the occupied voxels by the label written there.
  std::map<int, LidarCounts> per_class;
  size_t scans = 0, windows = 0, rays = 0;
  size_t window = 0, hold_out_every = 0;
  bool held_out = false;
  double score() const;
};

struct LidarConsistencyOptions {
  std::optional<OccupancyFormat> format;  // default: the folder's grid.yaml, else the extension
  std::optional<size_t> window;           // default: the folder's manifest.json, else 400
  bool held_out = false;                  // score against the held-out scans only (needs hold_out_every)
  std::optional<size_t> hold_out_every;   // default: the folder's manifest.json
};

// Scores every scan of `labels` (a folder, files named by frame) that the
// sequence holds. Throws DataError for a folder with no scan of the sequence,
// or --held-out on a folder generated without held-out scans.
LidarConsistency evaluate_lidar_consistency(const Sequence& sequence, const std::filesystem::path& labels,
                                            const LidarConsistencyOptions& options, Progress& progress);

std::string format_lidar_table(const LidarConsistency& result, const std::string& name, const Ontology& ontology);
// One folder: {"lidar": {"score": S, "recall": R, "free_violation": V,
// "per_class": {...}, "rays": N, ..., "pred": P}}; several: {"lidar": [...]},
// one such object per folder, in order.
std::string lidar_json(const std::vector<std::pair<std::string, LidarConsistency>>& results, const Ontology& ontology);

}  // namespace wildocc
