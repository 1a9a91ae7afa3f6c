#include "core/formats/occupancy_io.h"

#include "core/common/atomic_file.h"
#include "core/common/error.h"
#include "core/formats/cloud_io.h"
#include "core/formats/npy.h"
#include "core/formats/npz.h"
#include "core/grid/grid_remap.h"
#include "core/ontology/ontology.h"

namespace wildocc {
namespace fs = std::filesystem;

namespace {

void check_label(const Ontology& ontology, long label, const fs::path& file, const std::string& where) {
  if (label < 0 || label > 255 || !ontology.is_known_occupancy(static_cast<uint8_t>(label))) {
    // The published WildOcc files carry raw RELLIS-3D ids: say so.
    const bool raw = label >= 0 && label <= 0xFFFF && ontology.is_known_raw(static_cast<uint16_t>(label));
    throw DataError(file, where + ": class id " + std::to_string(label) + " is not an occupancy class of " +
                              ontology.name() +
                              (raw ? " (it is a raw RELLIS-3D id: a published WildOcc label file reads as format "
                                     "wildocc-v1, e.g. --gt-format wildocc-v1 or --labels-format wildocc-v1)"
                                   : ""));
  }
}

// ---- WildOcc / nuScenes-Occupancy sparse rows ------------------------------

// An int64 (n, 4) C-order array of rows, or a DataError naming the file.
NpyArray read_rows(const fs::path& file, const char* columns) {
  NpyArray a = read_npy(file);
  if (a.dtype != "<i8") throw DataError(file, "dtype is " + a.dtype + ", expected int64 (<i8)");
  if (a.shape.size() != 2 || a.shape[1] != 4)
    throw DataError(file, "shape is " + shape_string(a.shape) + ", expected (n, 4) rows of " + columns);
  if (a.fortran_order) throw DataError(file, "Fortran-ordered arrays are not supported");
  return a;
}

OccupancyGrid read_sparse_rows(const fs::path& file, bool z_first, const GridSpec& spec, const Ontology& ontology) {
  const NpyArray a = read_rows(file, "[i, j, k, label]");
  OccupancyGrid grid(spec.dims);
  const int64_t* rows = a.as<int64_t>();
  for (size_t r = 0; r < a.shape[0]; ++r) {
    const int64_t* row = rows + 4 * r;
    const int64_t i = z_first ? row[2] : row[0], j = row[1], k = z_first ? row[0] : row[2];
    if (!grid.contains(i, j, k))
      throw DataError(file, "row " + std::to_string(r) + ": voxel (" + std::to_string(i) + ", " + std::to_string(j) +
                                ", " + std::to_string(k) + ") is outside the " + std::to_string(spec.dims[0]) + "×" +
                                std::to_string(spec.dims[1]) + "×" + std::to_string(spec.dims[2]) + " grid");
    const int64_t label = row[3] == 0 ? kIgnore : row[3];
    check_label(ontology, label, file, "row " + std::to_string(r));
    grid.set(static_cast<int>(i), static_cast<int>(j), static_cast<int>(k), static_cast<uint8_t>(label));
  }
  return grid;
}

void write_sparse_rows(const fs::path& file, const OccupancyGrid& grid, bool z_first) {
  std::vector<int64_t> rows;
  const auto& d = grid.dims();
  for (int i = 0; i < d[0]; ++i)
    for (int j = 0; j < d[1]; ++j)
      for (int k = 0; k < d[2]; ++k) {
        const uint8_t label = grid.at(i, j, k);
        if (label == kEmpty) continue;
        rows.insert(rows.end(), {z_first ? k : i, j, z_first ? i : k, label});
      }
  write_npy(file, make_npy("<i8", {rows.size() / 4, 4}, rows));
}

// ---- The published WildOcc labels (wildocc-v1) -----------------------------

OccupancyGrid read_wildocc_v1(const fs::path& file, const GridSpec& spec, const Ontology& ontology) {
  const GridSpec v1 = GridSpec::preset("wildocc-v1");
  const NpyArray a = read_rows(file, "[i, j, k, raw id]");
  OccupancyGrid grid(v1.dims);
  const int64_t* rows = a.as<int64_t>();
  for (size_t r = 0; r < a.shape[0]; ++r) {
    const int64_t* row = rows + 4 * r;
    if (!grid.contains(row[0], row[1], row[2]))
      throw DataError(file, "row " + std::to_string(r) + ": voxel (" + std::to_string(row[0]) + ", " +
                                std::to_string(row[1]) + ", " + std::to_string(row[2]) +
                                ") is outside the wildocc-v1 grid (100×100×40)");
    if (row[3] < 0 || row[3] > 0xFFFF || !ontology.is_known_raw(static_cast<uint16_t>(row[3])))
      throw DataError(file, "row " + std::to_string(r) + ": " + std::to_string(row[3]) + " is not a raw id of " +
                                ontology.name());
    grid.set(static_cast<int>(row[0]), static_cast<int>(row[1]), static_cast<int>(row[2]),
             ontology.to_occupancy(static_cast<uint16_t>(row[3])));
  }
  RemapResult moved;
  try {
    moved = remap_grid(grid, v1, spec);
  } catch (const Error& e) {
    throw DataError(file, std::string("wildocc-v1 into the requested grid: ") + e.what());
  }
  if (moved.occupied_outside > 0)
    throw DataError(file, std::to_string(moved.occupied_outside) + " occupied voxels fall outside the grid " +
                              spec.describe() + " (use --grid wildocc-v1 or paper)");
  return std::move(moved.grid);
}

// Occupancy id → the raw id written for it: the lowest raw id mapping to it
// (grass 3, tree 4, bush 19, puddle 31, mud 33, barrier 27, rubble 34,
// other 1 dirt, ignore 0 void), so reading back gives the same class.
std::array<int, 256> raw_ids_for_occupancy(const Ontology& ontology) {
  std::array<int, 256> raw;
  raw.fill(-1);
  for (const RawClass& c : ontology.raw_classes())
    if (raw[c.occupancy] < 0 || c.id < raw[c.occupancy]) raw[c.occupancy] = c.id;
  return raw;
}

void write_wildocc_v1(const fs::path& file, const OccupancyGrid& grid, const GridSpec& spec, const Ontology& ontology) {
  const GridSpec v1 = GridSpec::preset("wildocc-v1");
  const RemapResult moved = remap_grid(grid, spec, v1);
  if (moved.occupied_outside > 0)
    throw DataError(file, std::to_string(moved.occupied_outside) +
                              " occupied voxels lie outside the wildocc-v1 grid: it cannot hold this grid");
  const auto raw = raw_ids_for_occupancy(ontology);
  std::vector<int64_t> rows;
  const OccupancyGrid& g = moved.grid;
  for (int i = 0; i < v1.dims[0]; ++i)
    for (int j = 0; j < v1.dims[1]; ++j)
      for (int k = 0; k < v1.dims[2]; ++k) {
        const uint8_t label = g.at(i, j, k);
        if (label == kEmpty) continue;
        if (raw[label] < 0)
          throw DataError(file, "occupancy class " + std::to_string(label) + " has no raw id in " + ontology.name());
        rows.insert(rows.end(), {i, j, k, raw[label]});
      }
  write_npy(file, make_npy("<i8", {rows.size() / 4, 4}, rows));
}

// ---- SemanticKITTI voxel files ----------------------------------------------

fs::path kitti_stem(const fs::path& file) {
  const auto ext = file.extension();
  if (ext == ".bin" || ext == ".label" || ext == ".invalid" || ext == ".occluded") return fs::path(file).replace_extension();
  return file;
}

std::vector<uint8_t> unpack_bits(const fs::path& file, size_t voxels) {
  const std::string bytes = read_file(file);
  const size_t expected = (voxels + 7) / 8;
  if (bytes.size() != expected)
    throw DataError(file, std::to_string(bytes.size()) + " bytes, a bit-packed grid of " + std::to_string(voxels) +
                              " voxels needs " + std::to_string(expected));
  std::vector<uint8_t> bits(voxels);
  for (size_t n = 0; n < voxels; ++n) bits[n] = (static_cast<uint8_t>(bytes[n / 8]) >> (7 - n % 8)) & 1u;
  return bits;
}

std::string pack_bits(const std::vector<uint8_t>& bits) {
  std::string bytes((bits.size() + 7) / 8, '\0');
  for (size_t n = 0; n < bits.size(); ++n)
    if (bits[n]) bytes[n / 8] = static_cast<char>(static_cast<uint8_t>(bytes[n / 8]) | (0x80u >> (n % 8)));
  return bytes;
}

OccupancyGrid read_semantic_kitti(const fs::path& file, const GridSpec& spec, const Ontology& ontology) {
  const fs::path stem = kitti_stem(file);
  OccupancyGrid grid(spec.dims);
  const size_t n = grid.size();
  const fs::path label_file = fs::path(stem).replace_extension(".label");
  const fs::path bin_file = fs::path(stem).replace_extension(".bin");
  if (fs::exists(label_file)) {
    const std::string bytes = read_file(label_file);
    if (bytes.size() != 2 * n)
      throw DataError(label_file, std::to_string(bytes.size()) + " bytes, " + std::to_string(n) +
                                      " uint16 voxel labels need " + std::to_string(2 * n));
    const auto* labels = reinterpret_cast<const uint16_t*>(bytes.data());
    for (size_t v = 0; v < n; ++v) {
      check_label(ontology, labels[v], label_file, "voxel " + std::to_string(v));
      grid.labels()[v] = static_cast<uint8_t>(labels[v]);
    }
  } else if (fs::exists(bin_file)) {
    // Occupancy only: occupied voxels get "other".
    const auto bits = unpack_bits(bin_file, n);
    const OccupancyClass* other = ontology.find_occupancy("other");
    for (size_t v = 0; v < n; ++v)
      if (bits[v]) grid.labels()[v] = other ? other->id : kIgnore;
  } else {
    throw DataError(stem, "neither " + label_file.filename().string() + " nor " + bin_file.filename().string() + " exists");
  }
  for (const char* mask : {"invalid", "occluded"})
    if (const fs::path f = fs::path(stem).replace_extension(std::string(".") + mask); fs::exists(f))
      grid.set_mask(mask, unpack_bits(f, n));
  // SemanticKITTI's .invalid voxels are left out of its evaluation: they read
  // as ignore (255), as the published WildOcc noise does. (They used to keep
  // their labels and be scored.)
  if (const auto* invalid = grid.mask("invalid"))
    for (size_t v = 0; v < n; ++v)
      if ((*invalid)[v]) grid.labels()[v] = kIgnore;
  return grid;
}

void write_semantic_kitti(const fs::path& file, const OccupancyGrid& grid) {
  const fs::path stem = kitti_stem(file);
  std::vector<uint8_t> occupied(grid.size());
  std::vector<uint16_t> labels(grid.size());
  for (size_t v = 0; v < grid.size(); ++v) {
    const uint8_t l = grid.labels()[v];
    occupied[v] = l != kEmpty && l != kIgnore;
    labels[v] = l;
  }
  write_file_atomically(fs::path(stem).replace_extension(".bin"), pack_bits(occupied));
  write_file_atomically(fs::path(stem).replace_extension(".label"),
                        std::string_view(reinterpret_cast<const char*>(labels.data()), labels.size() * 2));
  std::vector<uint8_t> invalid(grid.size());
  for (size_t v = 0; v < grid.size(); ++v) invalid[v] = grid.labels()[v] == kIgnore;
  if (const auto* m = grid.mask("invalid")) invalid = *m;
  write_file_atomically(fs::path(stem).replace_extension(".invalid"), pack_bits(invalid));
  if (const auto* m = grid.mask("occluded")) write_file_atomically(fs::path(stem).replace_extension(".occluded"), pack_bits(*m));
}

// ---- Occ3D labels.npz --------------------------------------------------------

std::vector<uint8_t> dense_u8(const NpyArray& a, const GridSpec& spec, const fs::path& file, const std::string& name) {
  if (a.dtype != "|u1" && a.dtype != "|b1")
    throw DataError(file, name + ": dtype is " + a.dtype + ", expected uint8");
  const std::vector<size_t> expected{static_cast<size_t>(spec.dims[0]), static_cast<size_t>(spec.dims[1]),
                                     static_cast<size_t>(spec.dims[2])};
  if (a.shape != expected)
    throw DataError(file, name + ": shape is " + shape_string(a.shape) + ", the grid is " + shape_string(expected));
  if (a.fortran_order) throw DataError(file, name + ": Fortran-ordered arrays are not supported");
  return std::vector<uint8_t>(a.as<uint8_t>(), a.as<uint8_t>() + a.element_count());
}

OccupancyGrid read_occ3d(const fs::path& file, const GridSpec& spec, const Ontology& ontology, const OccupancyIoOptions& options) {
  const int free_label = options.occ3d_free_label;
  const auto arrays = read_npz(file, [&](const std::string& name) { return name == "semantics" || (name.starts_with("mask") && options.wants_mask(name)); });
  auto semantics = arrays.find("semantics");
  if (semantics == arrays.end()) throw DataError(file, "no 'semantics' array");
  OccupancyGrid grid(spec.dims);
  grid.labels() = dense_u8(semantics->second, spec, file, "semantics");
  for (size_t v = 0; v < grid.size(); ++v) {
    uint8_t& l = grid.labels()[v];
    if (l == free_label) l = kEmpty;
    else check_label(ontology, l, file, "semantics voxel " + std::to_string(v));
  }
  for (const auto& [name, array] : arrays)
    if (name.starts_with("mask")) grid.set_mask(name, dense_u8(array, spec, file, name));
  return grid;
}

void write_occ3d(const fs::path& file, const OccupancyGrid& grid, int free_label) {
  std::vector<size_t> shape{static_cast<size_t>(grid.dims()[0]), static_cast<size_t>(grid.dims()[1]),
                            static_cast<size_t>(grid.dims()[2])};
  std::vector<uint8_t> semantics = grid.labels();
  for (auto& l : semantics)
    if (l == kEmpty) l = static_cast<uint8_t>(free_label);
  std::map<std::string, NpyArray> arrays;
  arrays["semantics"] = make_npy("|u1", shape, semantics);
  for (const auto& [name, mask] : grid.masks())
    if (name.starts_with("mask")) arrays[name] = make_npy("|u1", shape, mask);
  // Occ3D readers index both masks unconditionally.
  for (const char* name : {"mask_lidar", "mask_camera"})
    if (!arrays.count(name)) arrays[name] = make_npy("|u1", shape, std::vector<uint8_t>(grid.size(), 1));
  write_npz(file, arrays);
}

// `wildocc generate`'s visibility masks lie beside its labels: NNNNNN.npy's
// in NNNNNN_masks.npz (docs/formats.md); each reader takes them from there.
OccupancyGrid with_masks_beside(OccupancyGrid grid, const fs::path& file, const GridSpec& spec, const OccupancyIoOptions& options) {
  if (options.masks && options.masks->empty()) return grid;
  const fs::path masks = masks_file_beside(file);
  if (!fs::exists(masks)) return grid;
  for (const auto& [name, array] : read_npz(masks, [&](const std::string& n) { return n.starts_with("mask") && options.wants_mask(n); }))
    if (name.starts_with("mask")) grid.set_mask(name, dense_u8(array, spec, masks, name));
  return grid;
}
}  // namespace

fs::path masks_file_beside(const fs::path& labels_file) {
  // The frame's name, before any dot: the studio keeps generate's grid of an
  // edited scan as NNNNNN.auto.npy, and both grids were seen alike.
  const std::string name = labels_file.filename().string();
  return labels_file.parent_path() / (name.substr(0, name.find('.')) + "_masks.npz");
}

std::string format_name(OccupancyFormat f) {
  switch (f) {
    case OccupancyFormat::WildOcc: return "wildocc";
    case OccupancyFormat::NuScenes: return "nuscenes";
    case OccupancyFormat::SemanticKitti: return "semantickitti";
    case OccupancyFormat::Occ3D: return "occ3d";
    case OccupancyFormat::Ply: return "ply";
    case OccupancyFormat::Pcd: return "pcd";
    case OccupancyFormat::WildOccV1: return "wildocc-v1";
  }
  return "?";
}

std::vector<std::string> format_names() {
  return {"wildocc", "surroundocc", "wildocc-v1", "nuscenes", "openoccupancy", "semantickitti", "occ3d", "ply", "pcd"};
}

OccupancyFormat parse_format(const std::string& name) {
  for (auto f : {OccupancyFormat::WildOcc, OccupancyFormat::NuScenes, OccupancyFormat::SemanticKitti,
                 OccupancyFormat::Occ3D, OccupancyFormat::Ply, OccupancyFormat::Pcd, OccupancyFormat::WildOccV1})
    if (format_name(f) == name) return f;
  if (name == "surroundocc") return OccupancyFormat::WildOcc;
  if (name == "openoccupancy") return OccupancyFormat::NuScenes;
  throw Error("unknown occupancy format '" + name + "' (wildocc, wildocc-v1, nuscenes, semantickitti, occ3d, ply, pcd)");
}

std::optional<OccupancyFormat> guess_format(const fs::path& file) {
  const auto ext = file.extension().string();
  if (ext == ".npy") return OccupancyFormat::WildOcc;
  if (ext == ".npz") return OccupancyFormat::Occ3D;
  if (ext == ".bin" || ext == ".label" || ext == ".invalid" || ext == ".occluded") return OccupancyFormat::SemanticKitti;
  if (ext == ".ply") return OccupancyFormat::Ply;
  if (ext == ".pcd") return OccupancyFormat::Pcd;
  return std::nullopt;
}

OccupancyGrid read_occupancy(const fs::path& file, OccupancyFormat format, const GridSpec& spec,
                             const Ontology& ontology, const OccupancyIoOptions& options) {
  if (format != OccupancyFormat::SemanticKitti && !fs::exists(file)) throw DataError(file, "file does not exist");
  switch (format) {
    case OccupancyFormat::WildOcc: return with_masks_beside(read_sparse_rows(file, false, spec, ontology), file, spec, options);
    case OccupancyFormat::WildOccV1: return read_wildocc_v1(file, spec, ontology);
    case OccupancyFormat::NuScenes: return read_sparse_rows(file, true, spec, ontology);
    case OccupancyFormat::SemanticKitti: return read_semantic_kitti(file, spec, ontology);
    case OccupancyFormat::Occ3D: return read_occ3d(file, spec, ontology, options);
    case OccupancyFormat::Ply:
    case OccupancyFormat::Pcd: return voxel_cloud_to_grid(read_point_cloud(file), spec, ontology, file);
  }
  throw Error("unreachable");
}

void write_occupancy(const fs::path& file, const OccupancyGrid& grid, OccupancyFormat format, const GridSpec& spec,
                     const Ontology& ontology, const OccupancyIoOptions& options) {
  if (grid.dims() != spec.dims) throw Error("write_occupancy: grid dimensions differ from the grid spec");
  switch (format) {
    case OccupancyFormat::WildOcc: return write_sparse_rows(file, grid, false);
    case OccupancyFormat::WildOccV1: return write_wildocc_v1(file, grid, spec, ontology);
    case OccupancyFormat::NuScenes: return write_sparse_rows(file, grid, true);
    case OccupancyFormat::SemanticKitti: return write_semantic_kitti(file, grid);
    case OccupancyFormat::Occ3D: return write_occ3d(file, grid, options.occ3d_free_label);
    case OccupancyFormat::Ply:
    case OccupancyFormat::Pcd: return write_point_cloud(file, grid_to_voxel_cloud(grid, spec, ontology));
  }
}

}  // namespace wildocc

namespace wildocc {

PointCloud grid_to_voxel_cloud(const OccupancyGrid& grid, const GridSpec& spec, const Ontology& ontology) {
  PointCloud cloud;
  for (size_t v = 0; v < grid.size(); ++v) {
    const uint8_t label = grid.labels()[v];
    if (label == kEmpty) continue;
    const auto [i, j, k] = spec.unravel(v);
    const Eigen::Vector3d c = spec.center(i, j, k);
    cloud.positions.push_back({static_cast<float>(c.x()), static_cast<float>(c.y()), static_cast<float>(c.z())});
    cloud.labels.push_back(label);
    const OccupancyClass* cls = ontology.find_occupancy(label);
    cloud.colors.push_back(cls ? cls->color : Rgb{0, 0, 0});
  }
  return cloud;
}

OccupancyGrid voxel_cloud_to_grid(const PointCloud& cloud, const GridSpec& spec, const Ontology& ontology,
                                  const fs::path& origin) {
  if (cloud.labels.size() != cloud.size()) throw DataError(origin, "cloud has no per-point 'label' field");
  OccupancyGrid grid(spec.dims);
  for (size_t p = 0; p < cloud.size(); ++p) {
    const auto& q = cloud.positions[p];
    const auto voxel = spec.voxel_of(Eigen::Vector3d(q[0], q[1], q[2]));
    if (!voxel) throw DataError(origin, "point " + std::to_string(p) + " lies outside the grid");
    check_label(ontology, cloud.labels[p], origin, "point " + std::to_string(p));
    grid.set((*voxel)[0], (*voxel)[1], (*voxel)[2], static_cast<uint8_t>(cloud.labels[p]));
  }
  return grid;
}

}  // namespace wildocc
