#pragma once
// `wildocc generate`: the ground-truth pipeline over a sequence, one world-
// frame reconstruction per window, every scan's grid derived from it.
//   OUT/NNNNNN.npy         WildOcc rows [i, j, k, label] (SPEC §3)
//   OUT/NNNNNN_masks.npz   mask_lidar: the voxels the window's LiDAR rays saw (lidar_masks.h; --no-masks: none)
//   OUT/NNNNNN_vote.npz    per row: confidence (winning votes / k), nearest_distance (m)
//   OUT/grid.yaml, OUT/manifest.json (config, version, hash, per-window stage timings)
//   OUT/intermediate/window_FFFFFF/  aggregated.ply and the meshes (--save-intermediate)
// Resumable: a scan whose own side file records this config's hash (and the
// digests of its .npy and masks file, scan_record.h) is skipped, and a window with nothing
// left to do is not reconstructed. A scan of another config is rewritten, or,
// with OnConfigChange::Refuse, the run stops before any work. The manifest
// lists every window written so far with the config hash that wrote it.
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/pipeline/gt_config.h"

namespace wildocc {

class Sequence;
class Progress;

struct WindowReport {
  size_t first = 0, last = 0;
  size_t raw_points = 0, points = 0, ground_points = 0, non_ground_points = 0;
  size_t faces = 0;
  size_t scans_written = 0;
  std::map<std::string, double> seconds;  // per stage
  std::map<std::string, std::pair<int, double>> depths;  // per mesh: Poisson depth, finest cell (m)
  std::map<std::string, size_t> surface_points;            // per mesh: points given to Poisson
  std::map<std::string, size_t> tiles;                   // per mesh: reconstructions run (1 untiled)
  std::map<std::string, size_t> pieces_dropped;          // per mesh: small pieces dropped (min_piece_faces)
  // Non-ground meshes not solved: fewer than kFewestSurfacePoints of the window's points were theirs
  // (their count here). Said in the run's output, never silent: their classes then come from points only.
  std::map<std::string, size_t> meshes_skipped;
  size_t unlabelled_points = 0;  // AggregatedCloud::unlabelled_points
  // Voxels written per occupancy class (255: ignore), summed over the window's scans written.
  std::map<int, size_t> voxels_by_class;
  // What the masks files hold (with masks on): each array written, or why
  // not ("mask_camera" → "not written: no camera extrinsics (transforms.yaml)").
  std::map<std::string, std::string> masks;
  // Of the window's scans, how many the idle-class thread had traversed for
  // mask_lidar before the reconstruction ended (lidar_masks.h, VisibilityAhead).
  size_t scans_traversed_ahead = 0;
  double peak_rss_gb = 0;
};

struct GenerateReport {
  std::vector<WindowReport> windows;
  size_t scans_written = 0, scans_skipped = 0;  // skipped includes kept_edited
  size_t scans_kept_edited = 0;                  // hand-edited in the studio: never overwritten
  size_t scans_rewritten_other_config = 0;       // found holding another config's output
  double seconds = 0;
  size_t voxels_voted = 0;
  double vote_seconds = 0;
};

// `only_window_of`: process just the window holding that scan (the studio's
// "generate this window"); the other windows are left as they are.
// `frames`: write only these scans (a split's); a window still aggregates all
// of its scans, so a scan's grid is the same whether or not a split is given.
enum class OnConfigChange { Rewrite, Refuse };
GenerateReport generate_ground_truth(const Sequence& sequence, const std::filesystem::path& out, const GtConfig& config,
                                     Progress& progress, std::optional<size_t> only_window_of = std::nullopt,
                                     const std::optional<std::set<uint32_t>>& frames = std::nullopt,
                                     OnConfigChange on_change = OnConfigChange::Rewrite);

// What a run covers, for the parts of a sharded run (generate_shard.h).
struct GenerateScope {
  std::optional<size_t> only_window_of;
  std::optional<std::set<uint32_t>> frames;
  std::optional<std::set<size_t>> windows;  // first scans of the windows to do; the others are left as they are
  OnConfigChange on_change = OnConfigChange::Rewrite;
  // A part of a sharded run: holds OUT shared (its siblings write other
  // windows of the same folder at the same time), leaves OUT/manifest.json to
  // `generate --merge`, and hands each finished window to on_window.
  bool part = false;
  std::function<void(const WindowReport&)> on_window;
};
GenerateReport generate_ground_truth(const Sequence& sequence, const std::filesystem::path& out, const GtConfig& config,
                                     Progress& progress, const GenerateScope& scope);

// Throws the DataError that OnConfigChange::Refuse stops a run with when a
// selected scan of OUT holds another config's output; a dataset root checks
// every sequence with it before generating any (so nothing is written).
void refuse_other_config(const Sequence& sequence, const std::filesystem::path& out, const GtConfig& config,
                         const std::optional<std::set<uint32_t>>& frames = std::nullopt);

std::filesystem::path vote_side_path(const std::filesystem::path& out, uint32_t frame);
// The --save-intermediate folder of the window holding scan `scan` (window
// size from OUT/manifest.json's config); empty when there is none.
std::optional<std::filesystem::path> intermediate_folder(const std::filesystem::path& out, const Sequence& sequence,
                                                         size_t scan);
// The window [first, last) that produced scan `scan` of OUT (window size from
// OUT/manifest.json's config, else the default 400).
std::pair<size_t, size_t> window_of_scan(const std::filesystem::path& out, const Sequence& sequence, size_t scan);
double peak_rss_gb();

}  // namespace wildocc
