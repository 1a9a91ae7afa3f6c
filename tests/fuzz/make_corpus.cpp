// Writes the seed corpora of the fuzz harnesses, tests/fuzz/corpus/<harness>/,
// from a tiny synthetic sequence (core/synth) and the project's own writers,
// cut down so that every seed is a few KB:
//   make_corpus OUT_DIR
// The committed corpus is this program's output; rerun it after a format
// changes (docs/reliability.md). Same seed, same files.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "core/common/atomic_file.h"
#include "core/common/progress.h"
#include "core/editing/edit_history.h"
#include "core/editing/edited_labels.h"
#include "core/editing/review_progress.h"
#include "core/formats/cloud_io.h"
#include "core/formats/labels_folder.h"
#include "core/formats/npy.h"
#include "core/formats/npz.h"
#include "core/formats/occupancy_io.h"
#include "core/ontology/ontology.h"
#include "core/rellis/layout.h"
#include "core/rellis/poses.h"
#include "core/rellis/scan.h"
#include "core/rellis/sequence.h"
#include "core/synth/synth_sequence.h"
#include "tests/fuzz/fuzz_support.h"

#ifdef WILDOCC_HAVE_TORCH
#include "core/offocc/offocc_config.h"
#endif

namespace fs = std::filesystem;
using namespace wildocc;

namespace {

fs::path out_root;

void seed(const std::string& harness, const std::string& name, const std::string& bytes) {
  fuzz::write_bytes(out_root / harness / name, bytes);
}
void seed_file(const std::string& harness, const std::string& name, const fs::path& from) {
  seed(harness, name, read_file(from));
}
std::string bytes_of(const void* p, size_t n) { return std::string(static_cast<const char*>(p), n); }

// A temporary file written by a project writer, read back as bytes.
template <typename Write>
std::string through_file(const std::string& name, Write write) {
  const fs::path file = fuzz::scratch() / "writer" / name;
  fs::create_directories(file.parent_path());
  write(file);
  std::string bytes = read_file(file);
  fs::remove(file);
  return bytes;
}

// The block of `truth` (paper grid) starting at voxel `origin`, sized like fuzz::small_grid().
OccupancyGrid crop(const OccupancyGrid& truth, VoxelIndex origin) {
  const GridSpec small = fuzz::small_grid();
  OccupancyGrid out(small.dims);
  std::map<std::string, std::vector<uint8_t>> masks;
  for (const auto& [name, m] : truth.masks()) masks[name].assign(out.size(), 0);
  for (int i = 0; i < small.dims[0]; ++i)
    for (int j = 0; j < small.dims[1]; ++j)
      for (int k = 0; k < small.dims[2]; ++k) {
        const size_t from = truth.index(origin[0] + i, origin[1] + j, origin[2] + k), to = out.index(i, j, k);
        out.labels()[to] = truth.labels()[from];
        for (auto& [name, m] : masks) m[to] = (*truth.mask(name))[from];
      }
  for (auto& [name, m] : masks) out.set_mask(name, std::move(m));
  return out;
}

// The most occupied block of the truth, so that the seeds hold classes.
VoxelIndex busiest_block(const OccupancyGrid& truth, const GridSpec& paper) {
  const GridSpec small = fuzz::small_grid();
  VoxelIndex best{0, 0, 0};
  size_t best_count = 0;
  for (int i = 0; i + small.dims[0] <= paper.dims[0]; i += small.dims[0])
    for (int j = 0; j + small.dims[1] <= paper.dims[1]; j += small.dims[1])
      for (int k = 0; k + small.dims[2] <= paper.dims[2]; k += small.dims[2]) {
        const size_t n = crop(truth, {i, j, k}).occupied_count();
        if (n > best_count) best_count = n, best = {i, j, k};
      }
  return best;
}

// Keeps the first `keep` occupied voxels of `grid`, empties the rest.
OccupancyGrid first_occupied(const OccupancyGrid& grid, size_t keep) {
  OccupancyGrid out(grid.dims());
  size_t kept = 0;
  for (size_t v = 0; v < grid.size() && kept < keep; ++v)
    if (grid.labels()[v] != kEmpty && grid.labels()[v] != kIgnore) out.labels()[v] = grid.labels()[v], ++kept;
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_corpus OUT_DIR\n");
    return 2;
  }
  out_root = argv[1];
  const Ontology& ontology = Ontology::default_ontology();

  // A two-scan synthetic plot: the LiDAR files, calibration and exact truth.
  synth::SynthConfig config = synth::SynthConfig::preset("plot");
  config.scans = 2;
  config.lidar.columns = 1024;
  config.image_width = 160;
  config.image_height = 100;
  SilentProgress progress;
  const fs::path synth_root = fuzz::fresh_dir("synth");
  const fs::path seq_dir = synth::synthesize(synth_root, config, ontology, progress).sequence;
  const Sequence seq = Sequence::open(seq_dir, ontology);

  // Scans: a slice of records of the organized scan (the top beams hold the
  // sky's zero records, the middle returns) and the same slice of labels.
  const std::string bin = read_file(seq.scan_path(0)), label = read_file(*seq.label_path(0));
  const size_t records = bin.size() / 16;
  for (auto [name, first, count] : {std::tuple{"top", size_t{0}, size_t{64}}, std::tuple{"middle", records / 2, size_t{160}}}) {
    seed("fuzz_scan_bin", std::string(name) + ".bin", bin.substr(first * 16, count * 16));
    seed("fuzz_scan_label", std::string(name) + ".label", label.substr(first * 4, count * 4));
  }

  // Text calibration and poses, as the sequence writer wrote them.
  seed_file("fuzz_poses", "poses.txt", seq_dir / layout::kPoses);
  seed("fuzz_poses", "poses-release.txt", through_file("p.txt", [&](const fs::path& f) { write_poses(f, seq.poses(), false); }));
  seed_file("fuzz_calib_txt", "calib.txt", seq_dir / layout::kKittiCalib);
  seed_file("fuzz_camera_info", "camera_info.txt", seq_dir / layout::kCameraInfo);
  if (fs::exists(seq_dir / layout::kCameraDistortion))
    seed_file("fuzz_camera_info", "camera_distortion.txt", seq_dir / layout::kCameraDistortion);
  seed_file("fuzz_transforms_yaml", "transforms.yaml", seq_dir / layout::kCameraTransform);
  seed_file("fuzz_vel2os1_yaml", "vel2os1.yaml", seq_dir / layout::kVelodyneTransform);

  // Grids: the truth folder's grid.yaml, the presets, a labels folder's record.
  seed_file("fuzz_grid_yaml", "truth-grid.yaml", seq_dir / synth::kTruthDir / kLabelsFolderFile);
  for (const char* preset : {"paper", "wildocc-v2"}) seed("fuzz_grid_yaml", std::string(preset) + ".yaml", GridSpec::preset(preset).to_yaml());
  seed("fuzz_grid_yaml", "labels-folder-v1.yaml", through_file("lf/x", [&](const fs::path& f) {
         record_labels_folder(f.parent_path(), OccupancyFormat::WildOccV1, GridSpec::preset("wildocc-v1"));
         fs::copy_file(f.parent_path() / kLabelsFolderFile, f, fs::copy_options::overwrite_existing);
       }));

  // Ontology and pipeline config: the files the project ships.
  seed_file("fuzz_ontology", "rellis3d.yaml", fs::path(WILDOCC_SOURCE_DIR) / "resources/ontology/rellis3d.yaml");
  seed_file("fuzz_gt_config", "generate.yaml", fs::path(WILDOCC_SOURCE_DIR) / "resources/configs/generate.yaml");
  seed("fuzz_gt_config", "single.yaml", "mode: single\nvote: nearest\nk: 5\nwindow: 50\ntrim: none\nvoxelize: vertices\n");

  // Occupancy: the truth of scan 0, as the formats users have.
  const GridSpec paper = GridSpec::paper_default(), small = fuzz::small_grid();
  const OccupancyGrid truth = read_occupancy(synth::truth_path(seq_dir, seq.frame(0)), OccupancyFormat::Occ3D, paper, ontology);
  const OccupancyGrid rows = first_occupied(truth, 96);
  for (auto [format, name] : {std::pair{OccupancyFormat::WildOcc, "wildocc"}, std::pair{OccupancyFormat::NuScenes, "nuscenes"},
                              std::pair{OccupancyFormat::WildOccV1, "wildocc-v1"}}) {
    const std::string npy = through_file("g.npy", [&, fmt = format](const fs::path& f) { write_occupancy(f, rows, fmt, paper, ontology); });
    seed("fuzz_occupancy_npy", std::string(name) + ".npy", npy);
    if (format == OccupancyFormat::WildOcc) seed("fuzz_npy", "rows-i8.npy", npy);
  }
  seed("fuzz_npy", "mask-u1.npy", serialize_npy(make_npy("|u1", {4, 5}, std::vector<uint8_t>(20, 1))));
  seed("fuzz_npy", "confidence-f4.npy", serialize_npy(make_npy("<f4", {6}, std::vector<float>{0.2f, 0.4f, 1, 0.5f, 0.9f, 0.1f})));
  NpyArray fortran = make_npy("<u2", {2, 3}, std::vector<uint16_t>{1, 2, 3, 4, 5, 6});
  fortran.fortran_order = true;
  seed("fuzz_npy", "fortran-u2.npy", serialize_npy(fortran));

  const OccupancyGrid block = crop(truth, busiest_block(truth, paper));
  const std::string occ3d = through_file("labels.npz", [&](const fs::path& f) { write_occupancy(f, block, OccupancyFormat::Occ3D, small, ontology); });
  seed("fuzz_occ3d", "labels.npz", occ3d);
  seed("fuzz_npz", "occ3d-labels.npz", occ3d);

  // SemanticKITTI voxels: .label, .bin, .invalid, .occluded packed as fuzz::unpack_parts reads them.
  {
    const fs::path dir = fuzz::fresh_dir("kitti-writer");
    OccupancyGrid with_masks = block;
    std::vector<uint8_t> occluded(block.size(), 0);
    for (size_t v = 0; v < occluded.size(); v += 3) occluded[v] = 1;
    with_masks.set_mask("occluded", occluded);
    write_occupancy(dir / "000000.label", with_masks, OccupancyFormat::SemanticKitti, small, ontology);
    std::vector<std::optional<std::string>> parts(4);
    const char* ext[4] = {".label", ".bin", ".invalid", ".occluded"};
    for (size_t n = 0; n < 4; ++n)
      if (fs::exists(dir / (std::string("000000") + ext[n]))) parts[n] = read_file(dir / (std::string("000000") + ext[n]));
    seed("fuzz_semantickitti", "all-four.kitti", fuzz::pack_parts(parts));
    seed("fuzz_semantickitti", "bin-only.kitti", fuzz::pack_parts({std::nullopt, parts[1], std::nullopt, std::nullopt}));
  }

  // Side files: the vote's, for fuzz::small_generated_grid(), and an edit's provenance.
  {
    const size_t n = fuzz::small_generated_grid().occupied_count();
    std::vector<float> confidence(n), distance(n);
    for (size_t r = 0; r < n; ++r) confidence[r] = static_cast<float>(r % 15 + 1) / 15.0f, distance[r] = 0.01f * static_cast<float>(r % 9);
    seed("fuzz_npz", "vote.npz", through_file("v.npz", [&](const fs::path& f) {
           write_npz(f, {{"confidence", make_npy("<f4", {n}, confidence)}, {"nearest_distance", make_npy("<f4", {n}, distance)}});
         }));
    seed("fuzz_npz", "provenance.npz", through_file("p.npz", [&](const fs::path& f) {
           write_npz(f, {{"voxels", make_npy("<u4", {3}, std::vector<uint32_t>{4, 17, 399})},
                         {"provenance", make_npy("|u1", {3}, std::vector<uint8_t>{kManualEdit, kAcceptedPrediction, kManualEdit})}});
         }));
  }

  // Clouds and meshes: scan 0's returns, and the voxel centres of the block.
  {
    const Scan scan = seq.load_scan(0);
    PointCloud cloud;
    for (size_t p = 0; p < scan.points.size() && cloud.size() < 48; p += 37) {
      cloud.positions.push_back({scan.points[p].x, scan.points[p].y, scan.points[p].z});
      cloud.intensity.push_back(scan.points[p].intensity);
      cloud.labels.push_back(scan.labels[p]);
      cloud.source_scan.push_back(0);
    }
    const PointCloud voxels = grid_to_voxel_cloud(first_occupied(block, 40), small, ontology);
    for (auto [ext, harness] : {std::pair{".ply", "fuzz_ply_cloud"}, std::pair{".pcd", "fuzz_pcd"}}) {
      seed(harness, std::string("scan") + ext, through_file(std::string("c") + ext, [&](const fs::path& f) { write_point_cloud(f, cloud); }));
      seed(harness, std::string("voxels") + ext, through_file(std::string("v") + ext, [&](const fs::path& f) { write_point_cloud(f, voxels); }));
    }
    // A strip of the organized scan triangulated: 2 beams × 12 columns of returns.
    TriangleMesh mesh;
    const size_t columns = 12;
    for (size_t b = 0; b < 2; ++b)
      for (size_t c = 0; c < columns; ++c) {
        const LidarPoint& p = scan.points[std::min(scan.points.size() - 1, scan.points.size() / 2 + b * 1024 + c)];
        mesh.vertices.push_back({p.x, p.y, p.z});
        mesh.vertex_labels.push_back(static_cast<uint16_t>(3 + b));
        mesh.vertex_colors.push_back({static_cast<uint8_t>(20 * c), 120, static_cast<uint8_t>(200 - 50 * b)});
      }
    for (uint32_t c = 0; c + 1 < columns; ++c) {
      const uint32_t a = c, b = c + 1, d = static_cast<uint32_t>(columns) + c, e = d + 1;
      mesh.faces.push_back({a, d, b});
      mesh.faces.push_back({b, d, e});
    }
    seed("fuzz_ply_mesh", "strip.ply", through_file("m.ply", [&](const fs::path& f) { write_mesh(f, mesh); }));
    TriangleMesh bare = mesh;
    bare.vertex_colors.clear();
    bare.vertex_labels.clear();
    seed("fuzz_ply_mesh", "strip-bare.ply", through_file("b.ply", [&](const fs::path& f) { write_mesh(f, bare); }));
  }

  // Editing: an undo history of two steps, a journal, review marks.
  {
    EditHistory history;
    history.saved_hash = {{0, grid_hash(block)}, {1, 0x1234'5678'9abc'def0ull}};
    EditStep paint{"Paint grass (3 voxels)", {}};
    EditStep::Part part{0, {}, {}, {}};
    for (uint32_t v : {5u, 6u, 7u}) {
      part.edit.changes.push_back({v, block.labels()[v], 1});
      part.provenance_before.push_back(kFromVote);
      part.provenance_after.push_back(kManualEdit);
    }
    paint.parts.push_back(part);
    EditStep accept{"Accept prediction (box)", {}};
    EditStep::Part box{1, {}, {kFromVote, kFromVote}, {kAcceptedPrediction, kAcceptedPrediction}};
    box.edit.changes = {{11u, 0, 4}, {12u, 4, 0}};
    accept.parts.push_back(box);
    history.steps = {paint, accept};
    seed("fuzz_edit_history", "history.bin", through_file(".wildocc/history.bin", [&](const fs::path& f) { write_edit_history(f, history); }));

    OccupancyGrid current = block;
    std::vector<uint8_t> saved_provenance(block.size(), kFromVote), provenance = saved_provenance;
    for (size_t v : {3u, 50u, 222u}) current.labels()[v] = 5, provenance[v] = kManualEdit;
    seed("fuzz_journal", "000000.edits", through_file(".journal/000000.edits", [&](const fs::path& f) {
           write_journal(f, block, current, saved_provenance, provenance);
         }));
    seed("fuzz_journal", "empty.edits", through_file(".journal/000001.edits", [&](const fs::path& f) {
           write_journal(f, block, block, saved_provenance, saved_provenance);
         }));

    ReviewProgress review;
    review.mark(0, 17, ReviewMark::Done);
    review.mark(0, 18, ReviewMark::Skipped);
    review.mark(1, 399, ReviewMark::Done);
    seed("fuzz_review_progress", "review.json", through_file(".wildocc/review.json", [&](const fs::path& f) { write_review_progress(f, review); }));
  }

  // Split lists: the synthetic dataset's, and one naming the harness root's scan.
  seed_file("fuzz_split_list", "pt_train.lst", synth_root / layout::kSplitFiles[0]);
  seed_file("fuzz_split_list", "pt_test.lst", synth_root / layout::kSplitFiles[2]);
  seed("fuzz_split_list", "one-scan.lst",
       std::string("00000/") + layout::kScansDir + "/000000.bin 00000/" + layout::kLabelsDir + "/000000.label");

#ifdef WILDOCC_HAVE_TORCH
  // OFFOcc: checkpoint.json as train_offocc writes it, and a TorchScript model's MODEL.json.
  for (auto [name, modality] : {std::pair{"lidar", "lidar"}, std::pair{"camera", "camera"}}) {
    const std::string config_json = OffoccConfig::tiny().to_json();
    seed("fuzz_checkpoint_json", std::string(name) + ".json",
         std::string("{\n  \"best_val_miou\": 0.25,\n  \"config\": ") + config_json + ",\n  \"distill\": false,\n  \"epoch\": 2,\n" +
             "  \"last_val_iou\": 0.5,\n  \"last_val_miou\": 0.25,\n  \"modality\": \"" + modality + "\",\n  \"teacher\": \"\"\n}\n");
  }
  seed("fuzz_torchscript_json", "model.json", "{\"image_height\": 96, \"image_width\": 160, \"sweeps\": 10}\n");
  seed("fuzz_torchscript_json", "sweeps-only.json", "{\"sweeps\": 3}\n");
#endif

  size_t files = 0, bytes = 0;
  for (const auto& e : fs::recursive_directory_iterator(out_root))
    if (e.is_regular_file()) ++files, bytes += e.file_size();
  std::printf("make_corpus: %zu seeds, %zu bytes in %s\n", files, bytes, out_root.string().c_str());
  return 0;
}
