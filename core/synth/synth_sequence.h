#pragma once
// `wildocc synth`: a complete RELLIS-3D-layout sequence from a procedural
// scene, with the exact occupancy truth beside it.
//   ROOT/SEQ/...                  the sequence (SPEC §1 layout)
//   ROOT/SEQ/wildocc_truth/       NNNNNN.npz per scan (Occ3D layout: semantics,
//                                 mask_lidar, mask_camera) and grid.yaml
//   ROOT/SEQ/synth.yaml           the generator's settings
//   ROOT/pt_{train,val,test}.lst  split lists
#include <cstdint>
#include <filesystem>
#include <string>

#include "core/grid/grid_spec.h"
#include "core/synth/lidar.h"
#include "core/synth/scene.h"
#include "core/synth/trajectory.h"

namespace wildocc {
class Ontology;
class Progress;
}  // namespace wildocc

namespace wildocc::synth {

inline constexpr const char* kTruthDir = "wildocc_truth";

struct SynthConfig {
  uint64_t seed = 1;
  int scans = 200;
  std::string sequence_name = "00000";
  SceneConfig scene;  // trail_length is derived from the scan count
  TrajectoryConfig trajectory;
  LidarConfig lidar;
  int image_width = 480, image_height = 300;  // RELLIS intrinsics scaled from 1920×1200
  int image_every = 1;                        // 0: no images
  int jpeg_quality = 90;
  int window = 400;  // scans whose returns make one observed mask (the GT pipeline's window)
  GridSpec grid;
  bool write_truth = true;

  // Named sizes: "plot" (20 scans, a test plot), "small" (200), "trail" (2000, ~400 m).
  static SynthConfig preset(const std::string& size);
};

struct SynthReport {
  int scans = 0;
  double seconds = 0;
  size_t returns = 0;
  size_t images = 0;
  size_t objects = 0;
  double trail_length = 0;
  std::filesystem::path sequence;
};

SynthReport synthesize(const std::filesystem::path& dataset_root, const SynthConfig& config, const Ontology& ontology,
                       Progress& progress);

// Truth file of a scan: ROOT/SEQ/wildocc_truth/NNNNNN.npz.
std::filesystem::path truth_path(const std::filesystem::path& sequence, uint32_t frame);

}  // namespace wildocc::synth
