#include "core/pipeline/generate.h"

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <chrono>
#include <fstream>
#include <functional>
#include <future>
#include <map>
#include <mutex>
#include <unordered_set>
#include <nlohmann/json.hpp>

#include "core/common/atomic_file.h"
#include "core/common/error.h"
#include "core/common/fnv1a.h"
#include "core/common/folder_lock.h"
#include "core/common/progress.h"
#include "core/common/thread_budget.h"
#include "core/editing/edited_labels.h"
#include "core/formats/cloud_io.h"
#include "core/formats/labels_folder.h"
#include "core/formats/npy.h"
#include "core/formats/npz.h"
#include "core/ontology/ontology.h"
#include "core/pipeline/aggregate.h"
#include "core/pipeline/generate_manifest.h"
#include "core/pipeline/camera_masks.h"
#include "core/pipeline/lidar_masks.h"
#include "core/pipeline/mesh_components.h"
#include "core/pipeline/range_normals.h"
#include "core/pipeline/reconstruct.h"
#include "core/pipeline/scan_record.h"
#include "core/pipeline/voxelize.h"
#include "core/pipeline/vote.h"
#include "core/pipeline/window_blocks.h"
#include "core/rellis/layout.h"
#include "core/rellis/sequence.h"

namespace wildocc {
namespace fs = std::filesystem;

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

fs::path label_path(const fs::path& out, uint32_t frame) { return out / (layout::frame_name(frame) + ".npy"); }

// The windows an earlier run recorded, so a resumed run keeps their entries.
std::map<size_t, nlohmann::json> previous_windows(const fs::path& out) {
  std::map<size_t, nlohmann::json> windows;
  try {
    const auto manifest = nlohmann::json::parse(read_file(out / "manifest.json"));
    for (const auto& w : manifest.at("windows"))
      if (w.contains("config_hash")) windows[w.at("first_scan").get<size_t>()] = w;
  } catch (const std::exception&) {
  }
  return windows;
}

// The .npy first, then the masks (when asked for), then the side file that
// vouches for both (scan_record.h). `masks`: name → one byte per voxel.
void write_scan_outputs(const fs::path& out, uint32_t frame, const VoteResult& vote, const GridSpec& grid,
                        const std::string& config_hash, const std::map<std::string, std::vector<uint8_t>>* masks) {
  std::vector<int64_t> rows;
  rows.reserve(vote.voxels.size() * 4);
  for (size_t q = 0; q < vote.voxels.size(); ++q) {
    const auto [i, j, k] = grid.unravel(vote.voxels[q]);
    rows.insert(rows.end(), {i, j, k, vote.labels[q]});
  }
  const std::string grid_bytes = serialize_npy(make_npy("<i8", {vote.voxels.size(), 4}, rows));
  // A scan rewritten without masks keeps none of a config before (a reader
  // would take them for this grid's).
  if (!masks) fs::remove(masks_path(out, frame));
  write_file_atomically(label_path(out, frame), grid_bytes);
  const std::vector<uint8_t> hash(config_hash.begin(), config_hash.end());
  const std::vector<uint64_t> digest{fnv1a(grid_bytes.data(), grid_bytes.size())};
  std::map<std::string, NpyArray> side{{"confidence", make_npy("<f4", {vote.confidence.size()}, vote.confidence)},
                                       {"nearest_distance", make_npy("<f4", {vote.nearest_distance.size()}, vote.nearest_distance)},
                                       {kConfigHashMember, make_npy("|u1", {hash.size()}, hash)},
                                       {kGridDigestMember, make_npy("<u8", {1}, digest)}};
  if (masks) {
    const fs::path file = masks_path(out, frame);
    const std::vector<size_t> shape{static_cast<size_t>(grid.dims[0]), static_cast<size_t>(grid.dims[1]),
                                    static_cast<size_t>(grid.dims[2])};
    std::map<std::string, NpyArray> arrays;
    for (const auto& [name, mask] : *masks) arrays[name] = make_npy("|u1", shape, mask);
    write_npz(file, arrays);
    // The file as it lies on disk (read back from the page cache: write_npz
    // writes through libzip, and its bytes are what a resume digests).
    const std::string bytes = read_file(file);
    side[kMasksDigestMember] = make_npy("<u8", {1}, std::vector<uint64_t>{fnv1a(bytes.data(), bytes.size())});
  }
  write_npz(vote_side_path(out, frame), side);
}

// What each selected scan needs; refuses before any work when `on_change` is
// Refuse and a scan of another config would be replaced.
struct ScanPlan {
  std::vector<bool> todo;  // per scan of the sequence
  size_t selected = 0, kept_edited = 0, other_config = 0;
};

ScanPlan plan_scans(const Sequence& seq, const fs::path& out, const std::string& hash, std::pair<size_t, size_t> range,
                    const std::optional<std::set<uint32_t>>& frames, OnConfigChange on_change,
                    const std::function<bool(size_t)>& in_scope = {}) {
  ScanPlan plan;
  plan.todo.assign(seq.size(), false);
  std::string other_hash;
  for (size_t i = range.first; i < range.second; ++i) {
    const uint32_t frame = seq.frame(i);
    if (frames && !frames->count(frame)) continue;
    if (in_scope && !in_scope(i)) continue;
    ++plan.selected;
    // A hand-edited scan (studio) is never overwritten, whatever the config.
    if (fs::exists(provenance_path(out, frame))) {
      ++plan.kept_edited;
      continue;
    }
    const ScanRecord record = read_scan_record(label_path(out, frame), vote_side_path(out, frame), hash);
    if (record.state == ScanState::OtherConfig) {
      ++plan.other_config;
      if (other_hash.empty()) other_hash = record.config_hash.empty() ? "none recorded" : record.config_hash;
    }
    plan.todo[i] = record.state != ScanState::Done;
  }
  if (on_change == OnConfigChange::Refuse && plan.other_config > 0)
    throw DataError(out, std::to_string(plan.other_config) + " scans were generated with another config (hash " + other_hash +
                             ", this run's is " + hash + "); --no-overwrite keeps them: use another --out, or drop --no-overwrite to rewrite them");
  return plan;
}

// The progress of a window read ahead: nothing shown (the bar is the current
// window's), but a cancel of the run stops it too.
class ReadAheadProgress final : public Progress {
 public:
  explicit ReadAheadProgress(const Progress& run) : run_(run) {}
  void begin(const std::string&, size_t) override {}
  void advance(size_t) override {}
  void end() override {}
  bool cancelled() const override { return run_.cancelled(); }

 private:
  const Progress& run_;
};

// Coarse ground + fine non-ground meshes, or one whole-scene mesh.
// `normals`: one per cloud point (range image), or empty (k-NN per mesh).
TriangleMesh reconstruct_window(const AggregatedCloud& cloud, const std::vector<Eigen::Vector3f>& normals,
                                const GtConfig& c, const std::vector<double>& thin_by_raw_id,
                                const std::vector<int>& own_mesh_of_raw_id, double cap,
                                WindowReport& report, const fs::path& intermediate) {
  struct Part {
    std::vector<Eigen::Vector3f> points, origins, normals;
  };
  // The points of one mesh (`takes`); surface_thin > 0 keeps the first point
  // (in the window's order: deterministic) of each cell of that size, or of
  // its class's size (surface_thin_classes): each size its own cells.
  auto split = [&](const std::function<bool(size_t)>& takes, double surface_thin) {
    Part part;
    std::map<double, std::unordered_set<uint64_t>> cells_of_size;
    for (size_t i = 0; i < cloud.size(); ++i)
      if (takes(i)) {
        const double own = thin_by_raw_id.empty() ? -1.0 : thin_by_raw_id[cloud.labels[i]];
        const double thin = own >= 0 ? own : surface_thin;
        if (thin > 0 && !cells_of_size[thin].insert(thinning_cell(cloud.points[i], thin)).second) continue;
        part.points.push_back(cloud.points[i]);
        part.origins.push_back(cloud.sensor_origin(i));
        if (!normals.empty()) part.normals.push_back(normals[i]);
      }
    return part;
  };
  auto settings = [&](int depth, double cell, double distance, double tile, double density_quantile) {
    return PoissonSettings{depth, c.normal_k, c.trim, distance, density_quantile, cap, cell, tile, c.tile_margin};
  };
  // Reports a reconstructed mesh and drops its small pieces (min_piece_faces).
  auto finish = [&](SurfaceResult r, const std::string& name) {
    report.tiles[name] = r.tiles;
    report.depths[name] = {r.depth, r.cell};
    report.seconds["normals"] += r.seconds_normals;
    report.seconds["poisson_" + name] += r.seconds_poisson;
    report.seconds["trim"] += r.seconds_trim;
    if (c.min_piece_faces > 1) {
      const auto t = std::chrono::steady_clock::now();
      size_t pieces = 0;
      r.mesh = without_small_pieces(r.mesh, static_cast<size_t>(c.min_piece_faces), &pieces, nullptr,
                                    r.seam_links);
      report.pieces_dropped[name] = pieces;
      report.seconds["pieces"] += std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
    }
    if (!intermediate.empty()) write_mesh(intermediate / (name + "_mesh.ply"), r.mesh);
    return std::move(r.mesh);
  };
  // Every Poisson solve of the window (a mesh, or each of its tiles) in a
  // child process of its own when the thread budget allows two or more at
  // once, each on one thread: the meshes are those of one after the other
  // (the one-thread-vs-all byte test checks it).
  const int processes = static_cast<int>(std::min<size_t>(
      static_cast<size_t>(thread_budget()), tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism)));
  struct Mesh {
    std::function<bool(size_t)> takes;  // which of the window's points
    int depth;
    double cell, distance, surface_thin, tile;
    std::string name;
    double density_quantile;
  };
  std::vector<Mesh> meshes;
  if (c.mode == ReconstructionMode::Single) {
    meshes.push_back({[](size_t) { return true; }, c.depth_single, c.cell_single, c.trim_distance_non_ground,
                      c.surface_thin_non_ground, c.tile, "scene", c.trim_density_quantile});
  } else {
    if (report.ground_points == 0) throw Error("the window has no ground points (classes: see ground_classes)");
    meshes.push_back({[&cloud](size_t i) { return cloud.ground[i] == 1; }, c.depth_ground, c.cell_ground, c.trim_distance_ground,
                      c.surface_thin_ground, c.tile, "ground", c.trim_density_quantile});
    const double non_ground_tile = c.tile_non_ground > 0 ? c.tile_non_ground : c.tile;
    // own_mesh_classes: each such class's points are a non-ground mesh of
    // their own, the rest of the non-ground another. (The predicates run
    // after this block: they capture only what outlives it.)
    const auto in_own_mesh = [&cloud, &own_mesh_of_raw_id](size_t i) {
      return !own_mesh_of_raw_id.empty() && own_mesh_of_raw_id[cloud.labels[i]] >= 0;
    };
    meshes.push_back({[&cloud, in_own_mesh](size_t i) { return cloud.ground[i] == 0 && !in_own_mesh(i); }, c.depth_non_ground, c.cell_non_ground,
                      c.trim_distance_non_ground, c.surface_thin_non_ground, non_ground_tile, "non_ground",
                      c.non_ground_density_quantile()});
    for (size_t k = 0; k < c.own_mesh_classes.size(); ++k)
      meshes.push_back({[&cloud, &own_mesh_of_raw_id, k](size_t i) { return cloud.ground[i] == 0 && own_mesh_of_raw_id[cloud.labels[i]] == static_cast<int>(k); },
                        c.depth_non_ground, c.cell_own_mesh > 0 ? c.cell_own_mesh : c.cell_non_ground, c.trim_distance_non_ground,
                        c.surface_thin_non_ground, non_ground_tile, "non_ground_" + c.own_mesh_classes[k], c.trim_density_quantile});
  }
  std::vector<Part> parts;
  std::vector<SurfaceJob> jobs;
  std::vector<Mesh> solved;  // the meshes with enough points to solve
  for (Mesh& m : meshes) {
    // The ground and scene meshes are always solved; a non-ground one when
    // kFewestSurfacePoints of the window's points (before the surface
    // thinning) are its.
    const bool always = m.name == "ground" || m.name == "scene";
    size_t taken = 0;
    for (size_t i = 0; i < cloud.size() && !always && taken < kFewestSurfacePoints; ++i) taken += m.takes(i);
    if (!always && taken < kFewestSurfacePoints) {
      report.meshes_skipped[m.name] = taken;
      continue;
    }
    parts.push_back(split(m.takes, m.surface_thin));
    report.surface_points[m.name] = parts.back().points.size();
    solved.push_back(std::move(m));
  }
  meshes = std::move(solved);
  for (size_t n = 0; n < meshes.size(); ++n) {
    const Mesh& m = meshes[n];
    jobs.push_back({parts[n].points, parts[n].origins, settings(m.depth, m.cell, m.distance, m.tile, m.density_quantile),
                    m.name, normals.empty() ? nullptr : &parts[n].normals});
  }
  std::vector<SurfaceResult> surfaces = reconstruct_surfaces(jobs, processes);
  TriangleMesh mesh;
  for (size_t n = 0; n < meshes.size(); ++n) {
    const TriangleMesh part = finish(std::move(surfaces[n]), meshes[n].name);
    const auto offset = static_cast<uint32_t>(mesh.vertices.size());
    mesh.vertices.insert(mesh.vertices.end(), part.vertices.begin(), part.vertices.end());
    for (auto f : part.faces) mesh.faces.push_back({f[0] + offset, f[1] + offset, f[2] + offset});
  }
  return mesh;
}

// The window's points whose voxels are occupied whatever the mesh (occupy_points).
std::vector<Eigen::Vector3f> points_that_occupy(const AggregatedCloud& cloud, const std::string& which) {
  std::vector<Eigen::Vector3f> chosen;
  if (which == "none") return chosen;
  for (size_t i = 0; i < cloud.size(); ++i)
    if (which == "all" || !cloud.ground[i]) chosen.push_back(cloud.points[i]);
  return chosen;
}

void save_aggregate(const AggregatedCloud& cloud, const Ontology& ontology, const fs::path& file) {
  PointCloud pc;
  for (size_t i = 0; i < cloud.size(); ++i) {
    pc.positions.push_back({cloud.points[i].x(), cloud.points[i].y(), cloud.points[i].z()});
    pc.labels.push_back(cloud.labels[i]);
    if (!cloud.intensity.empty()) pc.intensity.push_back(cloud.intensity[i]);
    pc.source_scan.push_back(cloud.scan[i]);
    const RawClass* cls = ontology.find_raw(cloud.labels[i]);
    pc.colors.push_back(cls ? cls->color : Rgb{0, 0, 0});
  }
  write_point_cloud(file, pc);
}

void write_manifest(const fs::path& out, const GtConfig& c, const Sequence& seq, const GenerateReport& r,
                    std::map<size_t, nlohmann::json> windows_by_first) {
  const std::string hash = c.hash(seq.ontology());
  for (const auto& w : r.windows) windows_by_first[w.first] = window_entry(w, hash);
  write_sequence_manifest(out, nlohmann::json::parse(c.to_json()), hash, seq.root(),
                          {r.scans_written, r.scans_skipped, r.scans_kept_edited, r.seconds}, windows_by_first);
}
}  // namespace

nlohmann::json window_entry(const WindowReport& w, const std::string& config_hash) {
  nlohmann::json entry = {{"first_scan", w.first}, {"last_scan", w.last}, {"raw_points", w.raw_points}, {"points", w.points},
          {"ground_points", w.ground_points}, {"non_ground_points", w.non_ground_points}, {"faces", w.faces},
          {"scans_written", w.scans_written}, {"seconds", w.seconds}, {"peak_rss_gb", w.peak_rss_gb},
          {"config_hash", config_hash}};
  if (!w.pieces_dropped.empty()) entry["pieces_dropped"] = w.pieces_dropped;
  entry["unlabelled_points"] = w.unlabelled_points;
  if (!w.masks.empty()) {
    entry["masks"] = w.masks;
    entry["scans_traversed_ahead"] = w.scans_traversed_ahead;  // by the idle-class thread; varies run to run
  }
  nlohmann::json by_class = nlohmann::json::object();  // occupancy id → voxels written
  for (const auto& [id, count] : w.voxels_by_class) by_class[std::to_string(id)] = count;
  entry["voxels_by_class"] = by_class;
  return entry;
}

void write_sequence_manifest(const fs::path& out, const nlohmann::json& config, const std::string& config_hash,
                             const fs::path& sequence_root, const SequenceTotals& totals,
                             const std::map<size_t, nlohmann::json>& windows_by_first) {
  nlohmann::json windows = nlohmann::json::array();
  for (const auto& [first, w] : windows_by_first) windows.push_back(w);
  const nlohmann::json manifest = {{"tool", "wildocc generate"}, {"version", kGenerateVersion}, {"sequence", sequence_root.string()},
                                   {"config_hash", config_hash}, {"config", config},
                                   {"scans_written", totals.scans_written}, {"scans_skipped", totals.scans_skipped},
                                   {"scans_kept_edited", totals.scans_kept_edited}, {"seconds", totals.seconds}, {"windows", windows}};
  write_file_atomically(out / "manifest.json", manifest.dump(2));
}

void refuse_other_config(const Sequence& seq, const fs::path& out, const GtConfig& c,
                         const std::optional<std::set<uint32_t>>& frames) {
  plan_scans(seq, out, c.hash(seq.ontology()), {0, seq.size()}, frames, OnConfigChange::Refuse);
}

fs::path vote_side_path(const fs::path& out, uint32_t frame) { return out / (layout::frame_name(frame) + "_vote.npz"); }

std::optional<fs::path> intermediate_folder(const fs::path& out, const Sequence& seq, size_t scan) {
  try {
    // Not the manifest's window list: a resumed run that skipped a window
    // does not list it.
    const auto manifest = nlohmann::json::parse(read_file(out / "manifest.json"));
    const size_t window = manifest.at("config").at("window");
    if (window == 0 || scan >= seq.size()) return std::nullopt;
    const size_t first = window_block_of(seq.size(), window, scan).first;
    const fs::path folder = out / "intermediate" / ("window_" + layout::frame_name(seq.frame(first)));
    if (fs::is_directory(folder)) return folder;
  } catch (const std::exception&) {
  }
  return std::nullopt;
}

std::pair<size_t, size_t> window_of_scan(const fs::path& out, const Sequence& seq, size_t scan) {
  size_t window = static_cast<size_t>(GtConfig{}.window);
  try {
    window = nlohmann::json::parse(read_file(out / "manifest.json")).at("config").at("window");
  } catch (const std::exception&) {
  }
  const WindowBlock block = window_block_of(seq.size(), std::max<size_t>(window, 1), scan);
  return {block.first, block.last};
}

double peak_rss_gb() {
  std::ifstream status("/proc/self/status");
  std::string key;
  while (status >> key) {
    if (key == "VmHWM:") {
      double kb = 0;
      status >> kb;
      return kb / 1e6 * 1.024;
    }
    status.ignore(512, '\n');
  }
  return 0;
}

GenerateReport generate_ground_truth(const Sequence& seq, const fs::path& out, const GtConfig& c, Progress& progress,
                                     std::optional<size_t> only_window_of, const std::optional<std::set<uint32_t>>& frames,
                                     OnConfigChange on_change) {
  GenerateScope scope;
  scope.only_window_of = only_window_of;
  scope.frames = frames;
  scope.on_change = on_change;
  return generate_ground_truth(seq, out, c, progress, scope);
}

GenerateReport generate_ground_truth(const Sequence& seq, const fs::path& out, const GtConfig& c, Progress& progress,
                                     const GenerateScope& scope) {
  const auto& only_window_of = scope.only_window_of;
  const auto& frames = scope.frames;
  if (seq.size() == 0) throw DataError(seq.root(), "the sequence has no scans");
  if (!seq.has_labels()) throw DataError(seq.root(), "the sequence has no labels to vote with");
  c.check();
  const auto start = Clock::now();
  fs::create_directories(out);
  const FolderLock lock =
      FolderLock::acquire(out, "wildocc generate", scope.part ? LockMode::Shared : LockMode::Exclusive);
  // Once: the parts of a sharded run share the folder (labels_folder.h).
  record_labels_folder_unless_same(out, OccupancyFormat::WildOcc, c.grid);
  const std::string hash = c.hash(seq.ontology());
  std::pair<size_t, size_t> range{0, seq.size()};
  const size_t window_size = static_cast<size_t>(c.window);
  if (only_window_of) {
    const WindowBlock block = window_block_of(seq.size(), window_size, *only_window_of);
    range = {block.first, block.last};
  }
  // The first scan of each scan's window, cut once (in_scope runs for every scan).
  std::vector<size_t> window_first(seq.size());
  for (const WindowBlock& b : window_blocks(seq.size(), window_size))
    std::fill(window_first.begin() + static_cast<std::ptrdiff_t>(b.first),
              window_first.begin() + static_cast<std::ptrdiff_t>(b.last), b.first);
  const auto in_scope = [&](size_t scan) { return !scope.windows || scope.windows->count(window_first[scan]); };
  const ScanPlan plan = plan_scans(seq, out, hash, range, frames, scope.on_change, in_scope);
  const auto recorded_windows = previous_windows(out);
  const double cap = c.memory_cap_gb > 0 ? c.memory_cap_gb * 1e9 : 0.7 * available_memory_bytes();
  const std::vector<double> thin_by_raw_id =
      c.surface_thin_classes.empty() ? std::vector<double>() : c.surface_thin_by_raw_id(seq.ontology());
  const std::vector<int> own_mesh_of_raw_id =
      c.own_mesh_classes.empty() ? std::vector<int>() : c.own_mesh_by_raw_id(seq.ontology());
  GenerateReport report;
  report.scans_kept_edited = plan.kept_edited;
  report.scans_rewritten_other_config = plan.other_config;
  struct PlannedWindow {
    size_t first, last;
    std::vector<size_t> todo;
  };
  std::vector<PlannedWindow> windows;
  for (const auto [first, last] : window_blocks(seq.size(), window_size)) {
    if (only_window_of && (*only_window_of < first || *only_window_of >= last)) continue;
    if (!in_scope(first)) continue;
    std::vector<size_t> todo;
    size_t selected = 0;
    for (size_t i = first; i < last; ++i) {
      if (frames && !frames->count(seq.frame(i))) continue;
      ++selected;
      if (plan.todo[i]) todo.push_back(i);
    }
    report.scans_skipped += selected - todo.size();
    if (!todo.empty()) windows.push_back({first, last, std::move(todo)});
  }
  // The next window's scans are read while this one is reconstructed: its
  // Poisson runs on one thread and leaves the other cores to the reading. Not
  // on a budget of one thread (the reading would be a second one).
  ReadAheadProgress read_ahead_progress(progress);
  std::future<AggregatedCloud> next_cloud;
  // The camera's rays, the same in every scan's grid (camera_masks.h); none
  // without its calibration, and the manifest says why.
  std::optional<CameraMasker> camera;
  const std::string no_camera_mask = camera_mask_unavailable(seq.calibration());
  if (c.masks && no_camera_mask.empty())
    camera.emplace(c.grid, seq.calibration(), CameraMasker::pixel_step_for(c.grid, seq.calibration()));
  for (size_t k = 0; k < windows.size(); ++k) {
    const size_t first = windows[k].first, last = windows[k].last;
    const std::vector<size_t>& todo = windows[k].todo;
    WindowReport w;
    w.first = first;
    w.last = last;
    const fs::path intermediate = c.save_intermediate ? out / "intermediate" / ("window_" + layout::frame_name(seq.frame(first))) : fs::path();
    // The window's rays, every return of every scan, traversed once
    // (lidar_masks.h), begun now on a thread of the idle class: it takes
    // what the aggregation, the normals and the Poisson solves leave of the
    // cores. At normal priority beside the solves it lost (world 101, 400
    // scans: the ground's solve went from 21 to 63 s, the window took 123 s).
    std::optional<VisibilityAhead> visibility_ahead;
    if (c.masks) visibility_ahead.emplace(seq, first, last, todo, c, progress, /*start_thread=*/true);
    auto t = Clock::now();
    const AggregatedCloud cloud = next_cloud.valid() ? next_cloud.get() : aggregate_window(seq, first, last, c, progress);
    w.seconds["aggregate"] = since(t);  // what was left of it when read ahead
    progress.check_cancelled();
    if (k + 1 < windows.size() && thread_budget() > 1)
      next_cloud = std::async(std::launch::async, [&seq, &c, &read_ahead_progress, next = windows[k + 1]] {
        return aggregate_window(seq, next.first, next.last, c, read_ahead_progress);
      });
    w.raw_points = cloud.raw_points;
    w.points = cloud.size();
    w.unlabelled_points = cloud.unlabelled_points;
    for (uint8_t g : cloud.ground) (g ? w.ground_points : w.non_ground_points)++;
    if (!intermediate.empty()) save_aggregate(cloud, seq.ontology(), intermediate / "aggregated.ply");

    std::vector<Eigen::Vector3f> normals;
    if (c.normals == "range_image") {
      t = Clock::now();
      normals = window_range_normals(seq, cloud);
      w.seconds["normals"] = since(t);  // the k-NN fallback adds to it
    }
    const MeshIndex mesh(reconstruct_window(cloud, normals, c, thin_by_raw_id, own_mesh_of_raw_id, cap, w, intermediate));
    w.faces = mesh.mesh().faces.size();
    const PointTileIndex occupying(points_that_occupy(cloud, c.occupy_points));
    t = Clock::now();
    const LabelledPoints labelled(cloud, seq.ontology(), c.unlabelled_points == "vote");
    w.seconds["vote_index"] = since(t);

    std::unique_ptr<WorldVisibility> visibility;
    if (c.masks) {
      t = Clock::now();
      visibility = visibility_ahead->finish();
      w.seconds["masks"] = since(t);  // the per-scan carry-over and the camera add their share below
      w.scans_traversed_ahead = visibility_ahead->scans_done_ahead();
      w.masks[kMaskLidar] = "written";
      w.masks[kMaskCamera] = camera ? "written: pixel step " + std::to_string(camera->pixel_step()) + " along u and v, " +
                                          std::to_string(camera->rays()) + " rays"
                                    : "not written: " + no_camera_mask;
    }

    progress.begin("grids " + std::to_string(first) + "-" + std::to_string(last - 1), todo.size());
    // Scans are independent given the window's mesh and points: several at a
    // time (each one's voxelize and vote are parallel too, but leave a core
    // idle in their serial parts: the face list, the grid scan, the writes).
    // Each scan's files depend on that scan alone, whatever the order.
    std::mutex report_mutex;
    size_t voxels = 0, finished = 0;
    double voxelize_sum = 0, vote_sum = 0, write_sum = 0, masks_sum = 0;  // summed over scans, some at once
    const auto t_grids = Clock::now();
    tbb::parallel_for(tbb::blocked_range<size_t>(0, todo.size(), 1), [&](const tbb::blocked_range<size_t>& range) {
      for (size_t n = range.begin(); n != range.end(); ++n) {
        progress.check_cancelled();
        const size_t i = todo[n];
        const Eigen::Isometry3d world_from_ego = seq.poses()[i] * c.grid.sensor_to_ego.inverse();
        auto t_scan = Clock::now();
        std::vector<uint8_t> occupied;
        voxelize_mesh(mesh, world_from_ego.inverse(), c.grid, c.voxelize, occupied);
        occupying.mark_voxels(world_from_ego.inverse(), c.grid, occupied);
        const double voxelize_seconds = since(t_scan);
        t_scan = Clock::now();
        const VoteResult vote = vote_labels(labelled, occupied, world_from_ego, c.grid, c.vote, c.k);
        const double this_vote_seconds = since(t_scan);
        t_scan = Clock::now();
        std::map<std::string, std::vector<uint8_t>> masks;
        if (visibility) masks[kMaskLidar] = visibility->mask(c.grid, world_from_ego, kMaskSamplesPerAxis);
        if (visibility && camera) masks[kMaskCamera] = camera->mask(occupied_voxels(c.grid, vote.voxels));
        const double mask_seconds = since(t_scan);
        t_scan = Clock::now();
        write_scan_outputs(out, seq.frame(i), vote, c.grid, hash, visibility ? &masks : nullptr);
        const double write_seconds = since(t_scan);
        const std::lock_guard lock(report_mutex);
        masks_sum += mask_seconds;
        voxelize_sum += voxelize_seconds;
        vote_sum += this_vote_seconds;
        write_sum += write_seconds;
        voxels += vote.voxels.size();
        for (uint8_t label : vote.labels) ++w.voxels_by_class[label];
        ++w.scans_written;
        progress.advance(++finished);
      }
    });
    progress.end();
    // The stages' shares of the loop's wall time, so a window's stages still
    // add up to its wall time.
    const double grids_wall = since(t_grids), summed = std::max(voxelize_sum + vote_sum + write_sum + masks_sum, 1e-12);
    if (visibility) w.seconds["masks"] += grids_wall * masks_sum / summed;
    w.seconds["voxelize"] = grids_wall * voxelize_sum / summed;
    w.seconds["vote"] = grids_wall * vote_sum / summed;
    w.seconds["write"] = grids_wall * write_sum / summed;
    const double vote_seconds = w.seconds["vote"];
    w.peak_rss_gb = peak_rss_gb();
    report.voxels_voted += voxels;
    report.vote_seconds += vote_seconds;
    report.scans_written += w.scans_written;
    report.windows.push_back(w);
    report.seconds = since(start);
    if (scope.on_window) scope.on_window(w);
    if (!scope.part) write_manifest(out, c, seq, report, recorded_windows);
  }
  report.seconds = since(start);
  if (!scope.part) write_manifest(out, c, seq, report, recorded_windows);
  return report;
}

}  // namespace wildocc
