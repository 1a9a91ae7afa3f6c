#pragma once
// Settings of the ground-truth pipeline (paper §III, SPEC §4), declared once:
// the CLI flags, the config file and the manifest all come from this struct.
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "core/grid/grid_spec.h"

namespace wildocc {

class Ontology;

enum class ReconstructionMode { CoarseToFine, Single };
// Knn: the majority of the k nearest labelled points; Nearest: the nearest
// one's class (SurroundOcc); InVoxel: the majority of those of the k nearest
// that lie inside the voxel when at least kInVoxelMinimum do, else Knn.
enum class VoteMode { Knn, Nearest, InVoxel };
enum class VoxelizeMode { Faces, Vertices };

struct GtConfig {
  int window = 400;                       // consecutive scans reconstructed at once
  ReconstructionMode mode = ReconstructionMode::CoarseToFine;
  std::vector<std::string> ground_classes{"grass", "dirt", "mud", "puddle", "water", "asphalt", "concrete"};
  double self_box[3] = {3.0, 3.0, 2.0};   // |x|,|y|,|z| of the robot itself, sensor frame
  double thin_ground = 0.10;              // duplicate thinning cell, metres
  double thin_non_ground = 0.04;
  // > 0: the Poisson input keeps one point per cell of this size (metres), the
  // first in the window's order; the vote and occupy_points keep every point
  // of the thinning above. 0: Poisson takes them all. Non-ground 0.12 m scored
  // better than all points at 80, 200 and 400 scans on three worlds, with a
  // fifth of the points to fit normals to (docs/ground-truth-pipeline.md,
  // "Surface thinning"); 0.16 lost geometry IoU on 80-scan windows.
  double surface_thin_ground = 0, surface_thin_non_ground = 0.12;
  // Raw class name → its own surface-thinning cell (metres, 0: no further
  // thinning), instead of the two above for points of that class. Trees at
  // 0.16 m: three quarters of the non-ground Poisson input were tree points
  // (238 k of 317 k, world 101), and their mesh lost nothing measurable for
  // half the solve (docs/ground-truth-pipeline.md, "Trees in a mesh of their
  // own"). (In the JSON only when set.)
  std::map<std::string, double> surface_thin_classes{{"tree", 0.16}};
  // Raw non-ground classes whose points make a Poisson mesh of their own
  // (non-ground settings, its own density trimming), apart from the rest of
  // the non-ground: with trees apart, the rest can be trimmed harder (below).
  // (In the JSON only when set.)
  std::vector<std::string> own_mesh_classes{"tree"};
  double crop_margin = 2.0;               // beyond the window's grids, metres
  int normal_k = 50;                      // MEASURED.md: k = 20 leaves 21 % of ground normals > 30° off
  // knn: the plane through each point's normal_k nearest window points;
  // range_image: the plane through its neighbours in its own scan's range
  // image (range_normals.h), k-NN only where that has none. (In the JSON
  // only when not knn.)
  std::string normals = "knn";
  // The depths used where the cell size below is 0 (paper_depths(), single
  // mode): non-ground depth 10 scored as depth 13 at a third of the time
  // (docs/ground-truth-pipeline.md); the paper's 13 stays a setting.
  int depth_ground = 8, depth_non_ground = 10, depth_single = 10;
  // > 0: resolution by size (issue 14): each mesh's depth is chosen from its
  // points' extent so that its finest octree cell is at most this many metres;
  // 0: the depth above. Cells 0.15 / 0.08 m scored above depths 8 / 10 at
  // 80, 200 and 400 scans on every world measured, and with the class
  // settings above reach the 95 / 88 on LiDAR-observed voxels of
  // unseen worlds at 400 scans (docs/ground-truth-pipeline.md). Naming a
  // depth in a config file or on the command line without its cell sets the
  // cell to 0. (Only written to the JSON when set, so the hash of a
  // depth-only config stays what it was.)
  double cell_ground = 0.15, cell_non_ground = 0.08, cell_single = 0;
  // > 0: the finest cell of the own_mesh_classes meshes, instead of
  // cell_non_ground. The trees at 0.12 m (depth 10 where the rest gets 11 on
  // a 400-scan window) scored the same as at 0.08 (−0.01…+0.06 on five
  // worlds) and brought the window under the 53 s on the mean
  // (docs/ground-truth-pipeline.md, "The defaults"). (In the JSON only when set.)
  double cell_own_mesh = 0.12;
  // > 0: every mesh is reconstructed in square XY tiles of this side (metres),
  // each with `tile_margin` metres of its neighbours' points (reconstruct.h);
  // 0: one reconstruction per mesh. (In the JSON only when set.)
  double tile = 0, tile_margin = 3.0;
  // > 0: the non-ground mesh alone is tiled, in tiles of this side (instead of
  // `tile`). Tiles let a by-size cell be met closely (a tile's extent picks its
  // depth) and their solves run in parallel processes. (In the JSON only when set.)
  double tile_non_ground = 0;
  // Voxels holding a point of the window (none | non_ground | all) are
  // occupied besides those the mesh touches: `all` closed most holes against
  // the synthetic truth (+3.9 IoU at 80 scans, +4.6 at 400, docs/ground-truth-
  // pipeline.md); `none` is the paper's pipeline. (In the JSON when not none.)
  std::string occupy_points = "all";
  // Returns of a class the ontology maps to ignore (void, sky: what a
  // labeller left unlabelled). drop: left out of everything; geometry (the
  // pipeline before issue 35): kept for the meshes and occupy_points, left
  // out of the vote, so their voxels take the nearest labelled class however
  // far; vote: kept for geometry and voting as ignore, a voxel whose vote
  // ignore wins is written 255. On three worlds with 19 % of their returns
  // void (synth --void-share), drop scored +0.9 geometry IoU over geometry
  // (94.46 vs 93.53, all voxels; 96.32 vs 95.60 observed) at the same mIoU
  // (81.08 vs 81.05) in two thirds of the time: void points are not ground
  // classes, so on the ground they went into the fine non-ground mesh. vote
  // wrote 255 on 73 % of the occupied voxels: the void points, thinned as
  // non-ground (0.04 m), outnumber the ground's (0.10 m) wherever the ground
  // is void (docs/ground-truth-pipeline.md, "Unlabelled returns").
  // (In the JSON when not geometry.)
  std::string unlabelled_points = "drop";
  std::string trim = "both";              // distance | density | both | none
  double trim_distance_ground = 0.30, trim_distance_non_ground = 0.15;
  double trim_density_quantile = 0.10;
  // ≥ 0: the quantile for the non-ground mesh (what own_mesh_classes leaves
  // of it), instead of trim_density_quantile; −1: that one. With trees in a
  // mesh of their own, 0.5 trimmed the rest's Poisson skin best (docs/ground-
  // truth-pipeline.md, "Trees in a mesh of their own"). (In the JSON when set.)
  double trim_density_quantile_non_ground = 0.5;
  double non_ground_density_quantile() const {
    return trim_density_quantile_non_ground >= 0 ? trim_density_quantile_non_ground : trim_density_quantile;
  }
  // > 1: after trimming, pieces of a mesh with fewer faces than this (faces
  // joined through edges, mesh_components.h) are dropped; 0: every piece kept.
  // 50 scored above keeping them at 80, 200 and 400 scans on three worlds
  // (+0.36 IoU at 400, all voxels) for 0.3 s a window (docs/ground-truth-
  // pipeline.md, "Small mesh pieces"). (In the JSON only when above 1.)
  int min_piece_faces = 50;
  VoxelizeMode voxelize = VoxelizeMode::Faces;
  VoteMode vote = VoteMode::Knn;
  int k = 15;
  // Per scan, NNNNNN_masks.npz beside the labels: mask_lidar, the voxels
  // some LiDAR ray of the window passed through or ended in (docs/
  // conventions.md, "Visibility masks"). In the JSON only when on, as the
  // list of the arrays the file holds: a run without masks writes what runs
  // wrote before there were any, under the same hash, and a run with them
  // has another hash, so the scans of one never pass for the other's on a
  // resume (--no-masks on the command line).
  bool masks = true;
  // ≥ 2: every hold_out_every-th scan of each window (the window's scans
  // N − 1, 2N − 1, …) stays out of its aggregation, its grid still written,
  // so that `eval --lidar --held-out` scores against returns the pipeline
  // never saw (docs/ground-truth-pipeline.md, "Quality without a truth").
  // 0: none. (In the JSON when set.)
  size_t hold_out_every = 0;
  bool held_out(size_t index_in_window) const {
    return hold_out_every > 0 && index_in_window % hold_out_every == hold_out_every - 1;
  }
  double memory_cap_gb = 0;               // 0: 70 % of the memory available at start
  bool save_intermediate = false;
  GridSpec grid;

  // The defaults before resolution by size (issue 14): the paper's depths
  // 8 / 10, one non-ground mesh, one density quantile; the rest as the
  // defaults of today (resources/configs/generate-paper-depths.yaml writes
  // it out). Its hash is no longer that of the defaults of then: the
  // pipeline's version and later keys went into the hash.
  static GtConfig paper_depths();
  // A depth asked for is the depth used: each sets its mesh's cell to 0
  // (the non-ground depth the own meshes' cell too), the config file's and
  // the command line's rule when a depth is named without its cell.
  void use_depth_ground(int depth) { depth_ground = depth, cell_ground = 0; }
  void use_depth_non_ground(int depth) { depth_non_ground = depth, cell_non_ground = cell_own_mesh = 0; }
  void use_depth_single(int depth) { depth_single = depth, cell_single = 0; }
  // YAML with the same keys as the fields (see resources/configs/generate.yaml).
  // A depth named without its cell size sets that cell to 0 (the depth is
  // used; depth_non_ground: the own meshes' cell too).
  static GtConfig from_yaml_file(const std::filesystem::path& file);
  // This config with the keys of `yaml` (a map, as in a config file; JSON is
  // YAML too) set: the Python module's generate(**settings). Throws Error for
  // a key the config does not have, the grid, or a value out of range.
  GtConfig with_settings(const std::string& yaml) const;
  std::string to_json() const;
  // What a scan's side file and the manifests record of the run that wrote
  // them: 16 hex digits of FNV-1a (64 bits) over to_json(), the ontology's
  // classes and mapping (ontology_digest_text) and the pipeline's version
  // (kGenerateVersion, generate_manifest.h), the same on every machine and
  // standard library. Changes whenever a setting, the ontology or the
  // pipeline's version changes what is written, so a rerun or resume with
  // another --ontology or another version of wildocc rewrites (or,
  // --no-overwrite, refuses) the first run's scans.
  std::string hash(const Ontology& ontology) const;
  // The same for the pipeline version `version` (hash(ontology) passes
  // kGenerateVersion).
  std::string hash(const Ontology& ontology, std::string_view version) const;
  // Throws Error for a value outside what the pipeline accepts.
  void check() const;
  std::vector<uint16_t> ground_raw_ids(const Ontology& ontology) const;
  // The surface_thin_classes cell of each raw id (65,536 entries), −1 where
  // the mesh's own surface_thin_* applies. Throws Error for a name the
  // ontology does not hold.
  std::vector<double> surface_thin_by_raw_id(const Ontology& ontology) const;
  // Per raw id (65,536 entries), the index in own_mesh_classes of its class,
  // −1 for the others. Throws Error for a name the ontology does not hold or
  // a ground class.
  std::vector<int> own_mesh_by_raw_id(const Ontology& ontology) const;
};

// What of an ontology the config hash covers, one line per class: ids,
// names, the raw → occupancy mapping, the dynamic and evaluated flags. Not
// the colours or the ontology's name: they change no grid, and a new colour
// should not send a dataset back through the pipeline.
std::string ontology_digest_text(const Ontology& ontology);

std::string mode_name(ReconstructionMode mode);
std::string vote_name(VoteMode mode);
ReconstructionMode parse_mode(const std::string& name);
VoteMode parse_vote(const std::string& name);

}  // namespace wildocc
