#include "core/pipeline/gt_config.h"

#include <cmath>

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdio>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/common/error.h"
#include "core/common/fnv1a.h"
#include "core/ontology/ontology.h"
#include "core/pipeline/generate_manifest.h"

namespace wildocc {

std::string mode_name(ReconstructionMode m) { return m == ReconstructionMode::CoarseToFine ? "c2f" : "single"; }
std::string vote_name(VoteMode v) { return v == VoteMode::Knn ? "knn" : v == VoteMode::Nearest ? "nearest" : "in_voxel"; }
ReconstructionMode parse_mode(const std::string& n) {
  if (n == "c2f") return ReconstructionMode::CoarseToFine;
  if (n == "single") return ReconstructionMode::Single;
  throw Error("unknown mode '" + n + "' (c2f, single)");
}
VoteMode parse_vote(const std::string& n) {
  if (n == "knn") return VoteMode::Knn;
  if (n == "nearest") return VoteMode::Nearest;
  if (n == "in_voxel") return VoteMode::InVoxel;
  throw Error("unknown vote '" + n + "' (knn, nearest, in_voxel)");
}

GtConfig GtConfig::paper_depths() {
  GtConfig c;
  c.cell_ground = c.cell_non_ground = c.cell_single = c.cell_own_mesh = 0;
  c.surface_thin_classes.clear();
  c.own_mesh_classes.clear();
  c.trim_density_quantile_non_ground = -1;
  return c;
}

namespace {
// Every key but the grid (which GridSpec reads from the file itself), onto `c`.
// The keys a config file (or a setting) may name, besides grid.
constexpr const char* kConfigKeys[] = {"window", "mode", "ground_classes", "thin_ground", "thin_non_ground", "surface_thin_ground", "surface_thin_non_ground", "surface_thin_classes", "own_mesh_classes", "crop_margin", "normal_k", "normals", "depth_ground", "depth_non_ground", "depth_single", "cell_ground", "cell_non_ground", "cell_single", "cell_own_mesh", "tile", "tile_margin", "tile_non_ground", "occupy_points", "unlabelled_points", "trim", "trim_distance_ground", "trim_distance_non_ground", "trim_density_quantile", "trim_density_quantile_non_ground", "min_piece_faces", "voxelize", "vote", "k", "masks", "hold_out_every", "memory_cap_gb"};

void read_config_keys(const YAML::Node& y, GtConfig& c) {
  auto get = [&](const char* key, auto& field) {
    if (y[key]) field = y[key].as<std::decay_t<decltype(field)>>();
  };
  get("window", c.window);
  if (y["mode"]) c.mode = parse_mode(y["mode"].as<std::string>());
  get("ground_classes", c.ground_classes);
  get("thin_ground", c.thin_ground);
  get("thin_non_ground", c.thin_non_ground);
  get("surface_thin_ground", c.surface_thin_ground);
  get("surface_thin_non_ground", c.surface_thin_non_ground);
  get("surface_thin_classes", c.surface_thin_classes);
  get("own_mesh_classes", c.own_mesh_classes);
  get("crop_margin", c.crop_margin);
  get("normal_k", c.normal_k);
  get("normals", c.normals);
  // A depth asked for is the depth used, unless the file names its cell too (below).
  if (y["depth_ground"]) c.use_depth_ground(y["depth_ground"].as<int>());
  if (y["depth_non_ground"]) c.use_depth_non_ground(y["depth_non_ground"].as<int>());
  if (y["depth_single"]) c.use_depth_single(y["depth_single"].as<int>());
  get("cell_ground", c.cell_ground);
  get("cell_non_ground", c.cell_non_ground);
  get("cell_single", c.cell_single);
  get("cell_own_mesh", c.cell_own_mesh);
  get("tile", c.tile);
  get("tile_margin", c.tile_margin);
  get("tile_non_ground", c.tile_non_ground);
  get("occupy_points", c.occupy_points);
  get("unlabelled_points", c.unlabelled_points);
  get("trim", c.trim);
  get("trim_distance_ground", c.trim_distance_ground);
  get("trim_distance_non_ground", c.trim_distance_non_ground);
  get("trim_density_quantile", c.trim_density_quantile);
  get("trim_density_quantile_non_ground", c.trim_density_quantile_non_ground);
  get("min_piece_faces", c.min_piece_faces);
  if (y["voxelize"]) c.voxelize = y["voxelize"].as<std::string>() == "vertices" ? VoxelizeMode::Vertices : VoxelizeMode::Faces;
  if (y["vote"]) c.vote = parse_vote(y["vote"].as<std::string>());
  get("k", c.k);
  get("masks", c.masks);
  get("hold_out_every", c.hold_out_every);
  get("memory_cap_gb", c.memory_cap_gb);
}
}  // namespace

GtConfig GtConfig::from_yaml_file(const std::filesystem::path& file) {
  GtConfig c;
  try {
    const YAML::Node y = YAML::LoadFile(file.string());
    read_config_keys(y, c);
    if (y["grid"]) c.grid = GridSpec::from_yaml_file(file);
    c.check();
    c.to_json();  // throws for text that is not UTF-8 (tests/fuzz/findings/fuzz_gt_config)
  } catch (const nlohmann::json::exception&) {
    throw DataError(file, "holds text that is not UTF-8");
  } catch (const YAML::Exception& e) {
    throw DataError(file, std::string("invalid config YAML: ") + e.what());
  } catch (const Error& e) {
    throw DataError(file, e.what());
  }
  return c;
}

GtConfig GtConfig::with_settings(const std::string& yaml) const {
  GtConfig c = *this;
  try {
    const YAML::Node y = YAML::Load(yaml);
    if (!y.IsMap() && !y.IsNull()) throw Error("settings: a map of config keys to values");
    if (y["grid"]) throw Error("settings: the grid comes from a grid.yaml or a config file, not a setting");
    for (const auto& entry : y) {
      const std::string key = entry.first.as<std::string>();
      if (std::none_of(std::begin(kConfigKeys), std::end(kConfigKeys), [&](const char* k) { return key == k; }))
        throw Error("settings: no config key '" + key + "' (resources/configs/generate.yaml lists them)");
    }
    read_config_keys(y, c);
    c.check();
  } catch (const YAML::Exception& e) {
    throw Error(std::string("settings: ") + e.what());
  }
  return c;
}

void GtConfig::check() const {
  const auto require = [](bool ok, const std::string& what) {
    if (!ok) throw Error("config: " + what);
  };
  require(window >= 1 && window <= 100000, "window must be 1–100000 scans");
  // 0: no thinning (every point kept). The floor keeps a cell's 21-bit index
  // (aggregate.cpp's thinning_cell) from wrapping within 10 km of the origin.
  for (double thin : {thin_ground, thin_non_ground})
    require(std::isfinite(thin) && (thin == 0 || (thin >= 0.005 && thin <= 10)),
            "thin_ground and thin_non_ground must be 0 (no thinning) or 0.005–10 m");
  for (double half : self_box)
    require(std::isfinite(half) && half >= 0 && half <= 50, "self_box half-sizes must be 0–50 m");
  for (int depth : {depth_ground, depth_non_ground, depth_single}) require(depth >= 1 && depth <= 16, "Poisson depths must be 1–16");
  require(k >= 1 && k <= 1000 && normal_k >= 1 && normal_k <= 1000, "k and normal_k must be 1–1000");
  require(trim == "distance" || trim == "density" || trim == "both" || trim == "none", "trim must be distance, density, both or none");
  for (double d : {trim_distance_ground, trim_distance_non_ground})
    require(std::isfinite(d) && (d == 0 || (d >= 0.01 && d <= 100)),
            "trim distances must be 0 (no distance trim) or 0.01–100 m");
  require(std::isfinite(crop_margin) && crop_margin >= 0 && crop_margin <= 1000, "crop_margin must be 0–1000 m");
  require(std::isfinite(memory_cap_gb) && memory_cap_gb >= 0 && memory_cap_gb <= 1e6,
          "memory_cap_gb must be 0 (70 % of the memory available) to 1000000");
  for (double cell : {cell_ground, cell_non_ground, cell_single, cell_own_mesh})
    require(std::isfinite(cell) && (cell == 0 || (cell >= 0.001 && cell <= 100)),
            "cell sizes must be 0 (use the depth) or 0.001–100 m");
  auto thin_ok = [](double thin) { return std::isfinite(thin) && (thin == 0 || (thin >= 0.01 && thin <= 10)); };
  for (double thin : {surface_thin_ground, surface_thin_non_ground})
    require(thin_ok(thin), "surface_thin_* must be 0 (no further thinning) or 0.01–10 m");
  for (const auto& [name, thin] : surface_thin_classes)
    require(thin_ok(thin), "surface_thin_classes: " + name + " must be 0 (no further thinning) or 0.01–10 m");
  for (double side : {tile, tile_non_ground})
    require(std::isfinite(side) && (side == 0 || (side >= 1 && side <= 100000)),
            "tile and tile_non_ground must be 0 (no tiles) or 1–100000 m");
  require(std::isfinite(tile_margin) && tile_margin >= 0 && tile_margin <= 100, "tile_margin must be 0–100 m");
  require(normals == "knn" || normals == "range_image", "normals must be knn or range_image");
  require(occupy_points == "none" || occupy_points == "non_ground" || occupy_points == "all",
          "occupy_points must be none, non_ground or all");
  require(hold_out_every != 1, "hold_out_every must be 0 (none) or at least 2 (1 would hold out every scan)");
  require(unlabelled_points == "geometry" || unlabelled_points == "drop" || unlabelled_points == "vote",
          "unlabelled_points must be geometry, drop or vote");
  // Above 0.9 the trim takes nearly all of every mesh (at 1, all but its densest faces).
  require(trim_density_quantile >= 0 && trim_density_quantile <= 0.9, "trim_density_quantile must be within [0, 0.9]");
  require(trim_density_quantile_non_ground == -1 ||
              (trim_density_quantile_non_ground >= 0 && trim_density_quantile_non_ground <= 0.9),
          "trim_density_quantile_non_ground must be -1 (as trim_density_quantile) or within [0, 0.9]");
  require(min_piece_faces >= 0 && min_piece_faces <= 1000000, "min_piece_faces must be 0 (keep every piece) to 1000000");
}

std::string GtConfig::to_json() const {
  nlohmann::json j = {{"window", window},
                      {"mode", mode_name(mode)},
                      {"ground_classes", ground_classes},
                      {"self_box", {self_box[0], self_box[1], self_box[2]}},
                      {"thin_ground", thin_ground},
                      {"thin_non_ground", thin_non_ground},
                      {"crop_margin", crop_margin},
                      {"normal_k", normal_k},
                      {"depth_ground", depth_ground},
                      {"depth_non_ground", depth_non_ground},
                      {"depth_single", depth_single},
                      {"trim", trim},
                      {"trim_distance_ground", trim_distance_ground},
                      {"trim_distance_non_ground", trim_distance_non_ground},
                      {"trim_density_quantile", trim_density_quantile},
                      {"voxelize", voxelize == VoxelizeMode::Faces ? "faces" : "vertices"},
                      {"vote", vote_name(vote)},
                      {"k", k},
                      {"grid", grid.to_yaml()}};
  if (cell_ground > 0) j["cell_ground"] = cell_ground;
  if (cell_non_ground > 0) j["cell_non_ground"] = cell_non_ground;
  if (cell_single > 0) j["cell_single"] = cell_single;
  if (cell_own_mesh > 0) j["cell_own_mesh"] = cell_own_mesh;
  if (occupy_points != "none") j["occupy_points"] = occupy_points;
  if (unlabelled_points != "geometry") j["unlabelled_points"] = unlabelled_points;
  if (surface_thin_ground > 0) j["surface_thin_ground"] = surface_thin_ground;
  if (surface_thin_non_ground > 0) j["surface_thin_non_ground"] = surface_thin_non_ground;
  if (!surface_thin_classes.empty()) j["surface_thin_classes"] = surface_thin_classes;
  if (!own_mesh_classes.empty()) j["own_mesh_classes"] = own_mesh_classes;
  if (trim_density_quantile_non_ground >= 0) j["trim_density_quantile_non_ground"] = trim_density_quantile_non_ground;
  if (normals != "knn") j["normals"] = normals;
  if (min_piece_faces > 1) j["min_piece_faces"] = min_piece_faces;
  if (tile > 0) j["tile"] = tile;
  if (tile_non_ground > 0) j["tile_non_ground"] = tile_non_ground;
  if (tile > 0 || tile_non_ground > 0) j["tile_margin"] = tile_margin;
  if (masks) j["masks"] = std::vector<std::string>{"mask_lidar", "mask_camera"};
  if (hold_out_every > 0) j["hold_out_every"] = hold_out_every;
  return j.dump(2);
}

std::string ontology_digest_text(const Ontology& ontology) {
  std::ostringstream out;
  for (const RawClass& c : ontology.raw_classes())
    out << "raw " << c.id << ' ' << c.name << " -> " << int(c.occupancy) << (c.dynamic ? " dynamic" : "") << '\n';
  for (const OccupancyClass& c : ontology.occupancy_classes())
    out << "occupancy " << int(c.id) << ' ' << c.name << (c.evaluated ? " evaluated" : "") << '\n';
  return out.str();
}

std::string GtConfig::hash(const Ontology& ontology) const { return hash(ontology, kGenerateVersion); }

std::string GtConfig::hash(const Ontology& ontology, std::string_view version) const {
  // std::hash was used before: its value differs between standard libraries.
  // The version goes in last, named as the manifests name the tool.
  const std::string json = to_json(), classes = ontology_digest_text(ontology);
  const std::string tool = "wildocc generate " + std::string(version);
  const uint64_t h = fnv1a(tool.data(), tool.size(), fnv1a(classes.data(), classes.size(), fnv1a(json.data(), json.size())));
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

std::vector<uint16_t> GtConfig::ground_raw_ids(const Ontology& ontology) const {
  std::vector<uint16_t> ids;
  for (const auto& name : ground_classes) {
    const RawClass* cls = ontology.find_raw(name);
    if (!cls) throw Error("ground class '" + name + "' is not in ontology " + ontology.name());
    ids.push_back(cls->id);
  }
  return ids;
}

std::vector<double> GtConfig::surface_thin_by_raw_id(const Ontology& ontology) const {
  std::vector<double> cells(65536, -1.0);
  for (const auto& [name, thin] : surface_thin_classes) {
    const RawClass* cls = ontology.find_raw(name);
    if (!cls) throw Error("surface_thin_classes: class '" + name + "' is not in ontology " + ontology.name());
    cells[cls->id] = thin;
  }
  return cells;
}

std::vector<int> GtConfig::own_mesh_by_raw_id(const Ontology& ontology) const {
  std::vector<int> mesh_of(65536, -1);
  for (size_t k = 0; k < own_mesh_classes.size(); ++k) {
    const std::string& name = own_mesh_classes[k];
    const RawClass* cls = ontology.find_raw(name);
    if (!cls) throw Error("own_mesh_classes: class '" + name + "' is not in ontology " + ontology.name());
    if (std::find(ground_classes.begin(), ground_classes.end(), name) != ground_classes.end())
      throw Error("own_mesh_classes: '" + name + "' is a ground class");
    if (mesh_of[cls->id] >= 0) throw Error("own_mesh_classes: '" + name + "' is named twice");
    mesh_of[cls->id] = static_cast<int>(k);
  }
  return mesh_of;
}

}  // namespace wildocc
