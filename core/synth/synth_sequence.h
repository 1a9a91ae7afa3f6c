#pragma once
// `wildocc synth`: a complete RELLIS-3D-layout sequence from a procedural
// scene, with the exact occupancy truth beside it.
//   ROOT/SEQ/...                  the sequence (SPEC §1 layout)
//   ROOT/SEQ/wildocc_truth/       NNNNNN.npz per scan (Occ3D layout: semantics,
//                                 mask_lidar, mask_lidar_hits, mask_camera) and grid.yaml
//   ROOT/SEQ/synth.yaml           the generator's settings
//   ROOT/pt_{train,val,test}.lst  split lists
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/grid/grid_spec.h"
#include "core/rellis/calibration.h"
#include "core/rellis/sequence_writer.h"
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
  // The camera's mount on the LiDAR (transforms.yaml); the release's values differ per sequence.
  Eigen::Isometry3d camera_to_lidar = default_camera_to_lidar();
  // Release layout (SequenceWriterLayout): extrinsics in another root, no
  // distortion file, poses without the final newline. Split lists are then
  // written by synthesize_release for all sequences at once.
  SequenceWriterLayout layout;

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

// A stand-in of the whole release, laid out exactly as its zips unpack side by side:
//   OUT/Rellis-3D/<seq>/   scans, labels, poses.txt, calib.txt, camera_info.txt, images (+ wildocc_truth/)
//   OUT/Rellis_3D/<seq>/   transforms.yaml, vel2os1.yaml (the cam2lidar zip's root)
//   OUT/Rellis-3D/pt_{train,val,test}.lst over all sequences, last lines without newline
// Sequence n is named 0000n, seeded seed + n, with its own camera mount.
std::vector<SynthReport> synthesize_release(const std::filesystem::path& out, const SynthConfig& config, int sequences,
                                            const Ontology& ontology, Progress& progress);
inline constexpr const char* kReleaseRoot = "Rellis-3D";
inline constexpr const char* kReleaseCalibrationRoot = "Rellis_3D";

// Truth file of a scan: ROOT/SEQ/wildocc_truth/NNNNNN.npz.
std::filesystem::path truth_path(const std::filesystem::path& sequence, uint32_t frame);

}  // namespace wildocc::synth
