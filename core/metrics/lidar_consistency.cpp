#include "core/metrics/lidar_consistency.h"

#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <nlohmann/json.hpp>
#include <unordered_map>

#include "core/common/atomic_file.h"
#include "core/common/error.h"
#include "core/common/progress.h"
#include "core/formats/labels_folder.h"
#include "core/grid/ray_visibility.h"
#include "core/grid/voxel_traversal.h"
#include "core/ontology/ontology.h"
#include "core/pipeline/gt_config.h"
#include "core/pipeline/lidar_masks.h"
#include "core/pipeline/voxelize.h"
#include "core/pipeline/window_blocks.h"
#include "core/rellis/layout.h"
#include "core/rellis/scan.h"
#include "core/rellis/sequence.h"

namespace wildocc {
namespace fs = std::filesystem;

namespace {
constexpr double kReturnCell = 0.05;  // returns are taken at the centres of 5 cm cells
constexpr double kTile = 4.0;         // and bucketed in 4 m tiles (xy) for the per-grid queries

struct ReturnCell {
  Eigen::Vector3d centre;
  uint8_t occupancy;  // the returns' class (a cell's returns of two classes are two cells)
  uint32_t count;
};

// The window's returns, deduplicated at 5 cm cells per class, in 4 m tiles.
class WindowReturns {
 public:
  void add(std::vector<uint64_t>& keyed) { all_.insert(all_.end(), keyed.begin(), keyed.end()); }
  void finish() {
    tbb::parallel_sort(all_.begin(), all_.end());
    for (size_t a = 0; a < all_.size();) {
      size_t b = a;
      while (b < all_.size() && all_[b] == all_[a]) ++b;
      const uint64_t cell = all_[a] >> 8;
      const auto occupancy = static_cast<uint8_t>(all_[a] & 0xFF);
      const Eigen::Vector3d centre = cell_centre_of_packed(cell);
      tiles_[tile_of(centre.x(), centre.y())].push_back({centre, occupancy, static_cast<uint32_t>(b - a)});
      a = b;
    }
    std::vector<uint64_t>().swap(all_);
  }
  template <class Visit>
  void for_each_in(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, Visit visit) const {
    for (auto tx = static_cast<int64_t>(std::floor(lo.x() / kTile)); tx <= static_cast<int64_t>(std::floor(hi.x() / kTile)); ++tx)
      for (auto ty = static_cast<int64_t>(std::floor(lo.y() / kTile)); ty <= static_cast<int64_t>(std::floor(hi.y() / kTile)); ++ty) {
        const auto it = tiles_.find(tile_key(tx, ty));
        if (it == tiles_.end()) continue;
        for (const ReturnCell& c : it->second) visit(c);
      }
  }
  // A return as one sortable word: its 5 cm cell in 56 bits (19, 19 and 18
  // bits: ±13 km in x and y, ±6.5 km in z), its class in the low 8.
  static uint64_t keyed(const Eigen::Vector3f& w, uint8_t occupancy) {
    const auto q = [](float v, int bits) {
      const int64_t bias = int64_t{1} << (bits - 1);
      return static_cast<uint64_t>(static_cast<int64_t>(std::floor(v / kReturnCell)) + bias) & ((uint64_t{1} << bits) - 1);
    };
    return ((q(w.x(), 19) << 37 | q(w.y(), 19) << 18 | q(w.z(), 18)) << 8) | occupancy;
  }

 private:
  static Eigen::Vector3d cell_centre_of_packed(uint64_t cell) {
    const auto axis = [&](int shift, int bits) {
      const int64_t bias = int64_t{1} << (bits - 1);
      return static_cast<double>(static_cast<int64_t>((cell >> shift) & ((uint64_t{1} << bits) - 1)) - bias) + 0.5;
    };
    return kReturnCell * Eigen::Vector3d(axis(37, 19), axis(18, 19), axis(0, 18));
  }
  static int64_t tile_key(int64_t tx, int64_t ty) { return (tx << 32) ^ (ty & 0xFFFFFFFF); }
  static int64_t tile_of(double x, double y) {
    return tile_key(static_cast<int64_t>(std::floor(x / kTile)), static_cast<int64_t>(std::floor(y / kTile)));
  }
  std::vector<uint64_t> all_;
  std::unordered_map<int64_t, std::vector<ReturnCell>> tiles_;
};

struct FolderSettings {
  size_t window = GtConfig{}.window, hold_out_every = 0;
  GtConfig self_box;  // the self box (and grid) the rays are cut with
};

FolderSettings folder_settings(const fs::path& dir, const LidarConsistencyOptions& o) {
  FolderSettings s;
  const fs::path manifest = dir / "manifest.json";
  if (fs::exists(manifest)) {
    try {
      const nlohmann::json config = nlohmann::json::parse(read_file(manifest)).at("config");
      s.window = config.value("window", s.window);
      s.hold_out_every = config.value("hold_out_every", size_t{0});
      if (config.contains("self_box"))
        for (size_t a = 0; a < 3; ++a) s.self_box.self_box[a] = config.at("self_box").at(a).get<double>();
    } catch (const std::exception& e) {
      throw DataError(manifest, std::string("not a generate manifest: ") + e.what());
    }
  }
  if (o.window) s.window = *o.window;
  if (o.hold_out_every) s.hold_out_every = *o.hold_out_every;
  if (s.window == 0) throw Error("eval --lidar: the window must be at least one scan");
  if (o.held_out && s.hold_out_every < 2)
    throw DataError(dir, "--held-out: the folder was generated without held-out scans (generate --hold-out-every N; "
                         "or give --hold-out-every N)");
  return s;
}

std::optional<fs::path> labels_file(const fs::path& dir, uint32_t frame, OccupancyFormat format) {
  const std::string name = layout::frame_name(frame);
  const char* ext = format == OccupancyFormat::Occ3D ? ".npz" : format == OccupancyFormat::SemanticKitti ? ".label" : ".npy";
  const fs::path file = dir / (name + ext);
  if (fs::exists(file)) return file;
  return std::nullopt;
}

OccupancyFormat folder_format_or_guess(const fs::path& dir, const std::optional<OccupancyFormat>& given) {
  if (const auto f = folder_format(dir, given)) return *f;
  for (const auto& entry : fs::directory_iterator(dir))
    if (const auto f = guess_format(entry.path()); f && (*f == OccupancyFormat::WildOcc || *f == OccupancyFormat::Occ3D))
      return *f;
  throw DataError(dir, "no occupancy grids (NNNNNN.npy or NNNNNN.npz) and no grid.yaml naming their format");
}

// Voxels within one voxel of any marked one (the 26 neighbours and itself).
std::vector<uint8_t> dilated(const GridSpec& g, const std::vector<uint8_t>& marked) {
  std::vector<uint8_t> out(marked.size(), 0);
  for (int i = 0; i < g.dims[0]; ++i)
    for (int j = 0; j < g.dims[1]; ++j)
      for (int k = 0; k < g.dims[2]; ++k) {
        if (!marked[g.linear_index(i, j, k)]) continue;
        for (int a = std::max(0, i - 1); a <= std::min(g.dims[0] - 1, i + 1); ++a)
          for (int b = std::max(0, j - 1); b <= std::min(g.dims[1] - 1, j + 1); ++b)
            for (int c = std::max(0, k - 1); c <= std::min(g.dims[2] - 1, k + 1); ++c) out[g.linear_index(a, b, c)] = 1;
      }
  return out;
}

bool occupied_or_face_neighbour(const GridSpec& g, const std::vector<uint8_t>& labels, int i, int j, int k) {
  const auto occupied = [&](int a, int b, int c) { return g.contains(a, b, c) && labels[g.linear_index(a, b, c)] != kEmpty; };
  return occupied(i, j, k) || occupied(i - 1, j, k) || occupied(i + 1, j, k) || occupied(i, j - 1, k) ||
         occupied(i, j + 1, k) || occupied(i, j, k - 1) || occupied(i, j, k + 1);
}

// Where a ray (voxel units, from + t·d) enters voxel (i, j, k): t at its box.
double entry_t(const Eigen::Vector3d& from, const Eigen::Vector3d& d, int i, int j, int k) {
  double t = 0;
  const int v[3] = {i, j, k};
  for (int a = 0; a < 3; ++a)
    if (d[a] != 0) t = std::max(t, std::min((v[a] - from[a]) / d[a], (v[a] + 1 - from[a]) / d[a]));
  return t;
}

// The scan's own returns rendered through its labels: each ray from the
// sensor walked to kDepthTolerance past its return; the first occupied voxel
// met is where the grid puts the surface that ray saw.
void render_own_sweep(const OccupancyGrid& grid, const GridSpec& g, const std::vector<LidarRay>& rays_in_ego,
                      const std::vector<uint8_t>& ray_class, std::map<int, LidarCounts>& counts) {
  for (size_t r = 0; r < rays_in_ego.size(); ++r) {
    const Eigen::Vector3d from = rays_in_ego[r].from.cast<double>(), to = rays_in_ego[r].to.cast<double>();
    if (!g.voxel_of(to)) continue;
    const double range = (to - from).norm();
    if (range <= 0) continue;
    const Eigen::Vector3d dir = (to - from) / range;
    const VoxelSegment s = to_voxel_units(g, from, from + (range + kDepthTolerance) * dir);
    const Eigen::Vector3d d = s.to - s.from;
    double hit = -1;
    uint8_t hit_label = kEmpty;
    traverse_voxels(g.dims, s, [&](int i, int j, int k) {
      hit_label = grid.labels()[g.linear_index(i, j, k)];
      if (hit_label == kEmpty) return true;
      hit = entry_t(s.from, d, i, j, k) * (range + kDepthTolerance);
      return false;
    });
    LidarCounts& n = counts[ray_class[r]];
    n.rendered += 1;
    if (hit < 0) n.missed += 1;
    else if (hit < range - kDepthTolerance) n.early += 1;
    else if (ray_class[r] == kIgnore || hit_label == ray_class[r]) n.agreeing_class += 1;
  }
}

// A scan's rays in its own grid's frame, with each return's class: the self
// box and the dynamic classes left out, as the returns above.
void own_sweep_in_ego(const Scan& scan, const GtConfig& c, const Ontology& ontology, std::vector<LidarRay>& rays,
                      std::vector<uint8_t>& ray_class) {
  const Eigen::Isometry3f ego_from_sensor = c.grid.sensor_to_ego.cast<float>();
  for (size_t p = 0; p < scan.points.size(); ++p) {
    const Eigen::Vector3f q(scan.points[p].x, scan.points[p].y, scan.points[p].z);
    const uint16_t label = scan.labelled ? scan.labels[p] : 0;
    const RawClass* cls = ontology.find_raw(label);
    if (in_self_box(q, c) || (cls && cls->dynamic)) continue;
    rays.push_back({ego_from_sensor.translation(), ego_from_sensor * q});
    ray_class.push_back(ontology.to_occupancy(label));
  }
}

// One scan's grid against the window's returns and rays.
std::map<int, LidarCounts> score_grid(const OccupancyGrid& grid, const GridSpec& g, const Eigen::Isometry3d& world_from_ego,
                                      const WindowReturns& returns, const WorldVisibility& seen_free) {
  std::map<int, LidarCounts> counts;
  const Eigen::Isometry3d ego_from_world = world_from_ego.inverse();
  const auto [lo, hi] = grid_footprint(ego_from_world, g);
  std::vector<uint8_t> holds_return(g.voxel_count(), 0);
  returns.for_each_in(lo, hi, [&](const ReturnCell& c) {
    const auto v = g.voxel_of(ego_from_world * c.centre);
    if (!v) return;
    const auto [i, j, k] = *v;
    holds_return[g.linear_index(i, j, k)] = 1;
    LidarCounts& n = counts[c.occupancy];
    n.returns += c.count;
    if (occupied_or_face_neighbour(g, grid.labels(), i, j, k)) n.recalled += c.count;
    if (grid.labels()[g.linear_index(i, j, k)] != kEmpty) n.recalled_in_voxel += c.count;
  });
  const std::vector<uint8_t> near = dilated(g, holds_return);
  const std::vector<uint8_t> seen = seen_free.mask(g, world_from_ego, kMaskSamplesPerAxis);
  for (size_t v = 0; v < g.voxel_count(); ++v) {
    const uint8_t label = grid.labels()[v];
    if (label == kEmpty) continue;
    LidarCounts& n = counts[label];
    n.occupied += 1;
    if (seen[v] && !near[v]) n.violating += 1;
  }
  return counts;
}
}  // namespace

double LidarConsistency::score() const { return all.depth_agreement(); }

LidarConsistency evaluate_lidar_consistency(const Sequence& seq, const fs::path& dir, const LidarConsistencyOptions& o,
                                            Progress& progress) {
  if (!fs::is_directory(dir)) throw DataError(dir, "not a folder of occupancy grids");
  const FolderSettings settings = folder_settings(dir, o);
  const OccupancyFormat format = folder_format_or_guess(dir, o.format);
  const GridSpec grid = recorded_grid(dir, format).value_or(GridSpec());
  const FolderGridReader reader = folder_grid_reader(dir, format, grid, "the labels' grid");
  GtConfig c = settings.self_box;
  c.grid = grid;
  c.hold_out_every = settings.hold_out_every;
  const Ontology& ontology = seq.ontology();
  LidarConsistency result;
  result.window = settings.window;
  result.hold_out_every = settings.hold_out_every;
  result.held_out = o.held_out;
  for (const WindowBlock& block : window_blocks(seq.size(), settings.window)) {
    std::vector<size_t> scored;
    std::vector<fs::path> files;
    for (size_t i = block.first; i < block.last; ++i)
      if (const auto file = labels_file(dir, seq.frame(i), format)) scored.push_back(i), files.push_back(*file);
    if (scored.empty()) continue;
    std::vector<size_t> reference;
    for (size_t i = block.first; i < block.last; ++i)
      if (!o.held_out || c.held_out(i - block.first)) reference.push_back(i);
    std::vector<Eigen::Isometry3d> grids;
    for (size_t i : scored) grids.push_back(world_from_ego(seq, i, grid));
    WorldVisibility seen_free(grid, grids, kMaskCellPerVoxel * grid.voxel_size);
    WindowReturns returns;
    std::mutex merge;
    std::atomic<size_t> rays{0}, done{0};
    progress.begin("lidar " + std::to_string(block.first) + "-" + std::to_string(block.last - 1), reference.size() + scored.size());
    tbb::parallel_for(size_t{0}, reference.size(), [&](size_t n) {
      if (progress.cancelled()) return;
      const size_t i = reference[n];
      const Scan scan = seq.load_scan(i);
      const Eigen::Isometry3d& pose = seq.poses()[i];
      const Eigen::Isometry3f pose_f = pose.cast<float>();
      std::vector<uint64_t> keyed;
      keyed.reserve(scan.points.size());
      size_t here = 0;
      for (size_t p = 0; p < scan.points.size(); ++p) {
        const Eigen::Vector3f q(scan.points[p].x, scan.points[p].y, scan.points[p].z);
        if (in_self_box(q, c)) continue;
        const Eigen::Vector3f w = pose_f * q;
        seen_free.add(pose_f.translation().cast<double>(), w.cast<double>());
        ++here;
        const uint16_t label = scan.labelled ? scan.labels[p] : 0;
        const RawClass* cls = ontology.find_raw(label);
        if (cls && cls->dynamic) continue;
        keyed.push_back(WindowReturns::keyed(w, ontology.to_occupancy(label)));
      }
      rays += here;
      const std::lock_guard lock(merge);
      returns.add(keyed);
      progress.advance(++done);
    });
    progress.check_cancelled();
    seen_free.finish();
    returns.finish();
    std::vector<std::map<int, LidarCounts>> per_scan(scored.size());
    tbb::parallel_for(size_t{0}, scored.size(), [&](size_t n) {
      if (progress.cancelled()) return;
      const OccupancyGrid labels = reader.read(files[n], format, ontology);
      per_scan[n] = score_grid(labels, grid, grids[n], returns, seen_free);
      // The scan is read again rather than kept from the pass above: a 400-scan
      // window's sweeps would hold about 1.2 GB.
      if (std::binary_search(reference.begin(), reference.end(), scored[n])) {
        std::vector<LidarRay> rays;
        std::vector<uint8_t> ray_class;
        own_sweep_in_ego(seq.load_scan(scored[n]), c, ontology, rays, ray_class);
        render_own_sweep(labels, grid, rays, ray_class, per_scan[n]);
      }
      const std::lock_guard lock(merge);
      progress.advance(++done);
    });
    progress.end();
    progress.check_cancelled();
    // Summed in scan order: the same figures whatever the thread count.
    for (const auto& counts : per_scan)
      for (const auto& [id, n] : counts) {
        result.per_class[id].add(n);
        result.all.add(n);
      }
    result.scans += scored.size();
    result.rays += rays;
    ++result.windows;
  }
  if (result.scans == 0) throw DataError(dir, "holds no grid of a scan of " + seq.root().string());
  return result;
}

std::string format_lidar_table(const LidarConsistency& r, const std::string& name, const Ontology& ontology) {
  std::string out;
  char line[256];
  std::snprintf(line, sizeof line, "%s: %zu scans in %zu windows of %zu, %zu rays%s\n", name.c_str(), r.scans, r.windows,
                r.window, r.rays, r.held_out ? (", held-out scans only (every " + std::to_string(r.hold_out_every) + "th)").c_str() : "");
  out += line;
  std::snprintf(line, sizeof line, "  score %.4f   surface recall %.4f (in the voxel itself %.4f)   free-space violation %.4f   depth agreement %.4f\n",
                r.score(), r.all.recall(), r.all.recall_in_voxel(), r.all.free_violation(), r.all.depth_agreement());
  out += line;
  out += "  class         returns    recall    occupied   violation    rendered    early   missed\n";
  for (const auto& [id, n] : r.per_class) {
    const OccupancyClass* cls = ontology.find_occupancy(static_cast<uint8_t>(id));
    std::snprintf(line, sizeof line, "  %-10s %10.0f   %7.4f  %10.0f     %7.4f  %10.0f   %6.4f   %6.4f\n",
                  cls ? cls->name.c_str() : std::to_string(id).c_str(), n.returns, n.recall(), n.occupied,
                  n.free_violation(), n.rendered, n.rendered > 0 ? n.early / n.rendered : 0.0,
                  n.rendered > 0 ? n.missed / n.rendered : 0.0);
    out += line;
  }
  return out;
}

namespace {
nlohmann::json lidar_object(const std::string& pred, const LidarConsistency& r, const Ontology& ontology) {
  nlohmann::json per_class = nlohmann::json::object();
  for (const auto& [id, n] : r.per_class) {
    const OccupancyClass* cls = ontology.find_occupancy(static_cast<uint8_t>(id));
    nlohmann::json entry = {{"returns", n.returns}, {"occupied", n.occupied}};
    if (n.returns > 0) entry["recall"] = n.recall();
    if (n.occupied > 0) entry["free_violation"] = n.free_violation();
    if (n.rendered > 0) entry["depth_agreement"] = n.depth_agreement(), entry["class_agreement"] = n.class_agreement();
    per_class[cls ? cls->name : std::to_string(id)] = entry;
  }
  return {{"score", r.score()},     {"recall", r.all.recall()}, {"free_violation", r.all.free_violation()},
          {"depth_agreement", r.all.depth_agreement()}, {"recall_in_voxel", r.all.recall_in_voxel()},
          {"class_agreement", r.all.class_agreement()}, {"rendered_rays", r.all.rendered},
          {"early", r.all.early}, {"missed", r.all.missed},
          {"per_class", per_class}, {"rays", r.rays},           {"scans", r.scans},
          {"windows", r.windows},   {"window", r.window},       {"held_out", r.held_out},
          {"hold_out_every", r.hold_out_every}, {"pred", pred}};
}
}  // namespace

std::string lidar_json(const std::vector<std::pair<std::string, LidarConsistency>>& results, const Ontology& ontology) {
  nlohmann::json lidar = nlohmann::json::array();
  for (const auto& [pred, r] : results) lidar.push_back(lidar_object(pred, r, ontology));
  const nlohmann::json j = {{"lidar", results.size() == 1 ? lidar.at(0) : lidar}};
  return j.dump(2) + "\n";
}

}  // namespace wildocc
