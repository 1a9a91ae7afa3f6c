#include "core/formats/cloud_io.h"

#include <pcl/PCLPointCloud2.h>
#include <pcl/PolygonMesh.h>
#include <pcl/common/io.h>
#include <pcl/io/pcd_io.h>
#include <pcl/console/print.h>
#include <pcl/io/ply_io.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include "core/common/atomic_file.h"
#include "core/common/error.h"
#include "core/formats/cloud_header_check.h"

namespace wildocc {
namespace fs = std::filesystem;

namespace {

// PCL prints its parser's complaints to stderr before our own refusal; a
// refusal is one "FILE: PROBLEM" line, so PCL is kept quiet while it reads.
class QuietPcl {
 public:
  QuietPcl() : before_(pcl::console::getVerbosityLevel()) { pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS); }
  ~QuietPcl() { pcl::console::setVerbosityLevel(before_); }
  QuietPcl(const QuietPcl&) = delete;
  QuietPcl& operator=(const QuietPcl&) = delete;

 private:
  pcl::console::VERBOSITY_LEVEL before_;
};

void add_field(pcl::PCLPointCloud2& cloud, const std::string& name, uint8_t datatype, uint32_t size) {
  pcl::PCLPointField field;
  field.name = name;
  field.offset = cloud.point_step;
  field.datatype = datatype;
  field.count = 1;
  cloud.fields.push_back(field);
  cloud.point_step += size;
}

template <typename T>
void put(pcl::PCLPointCloud2& cloud, size_t point, uint32_t offset, T value) {
  std::memcpy(&cloud.data[point * cloud.point_step + offset], &value, sizeof(T));
}

template <typename T>
T get(const pcl::PCLPointCloud2& cloud, size_t point, const pcl::PCLPointField& field) {
  T value{};
  std::memcpy(&value, &cloud.data[point * cloud.point_step + field.offset], sizeof(T));
  return value;
}

const pcl::PCLPointField* find_field(const pcl::PCLPointCloud2& cloud, const std::string& name) {
  for (const auto& f : cloud.fields)
    if (f.name == name) return &f;
  return nullptr;
}

float pack_rgb(const Rgb& c) {
  const uint32_t packed = (static_cast<uint32_t>(c[0]) << 16) | (static_cast<uint32_t>(c[1]) << 8) | c[2];
  float f;
  std::memcpy(&f, &packed, sizeof f);
  return f;
}

Rgb unpack_rgb(float f) {
  uint32_t packed;
  std::memcpy(&packed, &f, sizeof packed);
  return {static_cast<uint8_t>(packed >> 16), static_cast<uint8_t>(packed >> 8), static_cast<uint8_t>(packed)};
}

void check_attribute(size_t attribute_size, size_t n, const char* name) {
  if (attribute_size != 0 && attribute_size != n)
    throw Error(std::string("cloud attribute '") + name + "' has " + std::to_string(attribute_size) +
                " entries for " + std::to_string(n) + " points");
}

pcl::PCLPointCloud2 to_pcl(const std::vector<std::array<float, 3>>& xyz, const std::vector<float>& intensity,
                           const std::vector<uint16_t>& labels, const std::vector<Rgb>& colors,
                           const std::vector<uint32_t>& scans = {}) {
  const size_t n = xyz.size();
  check_attribute(intensity.size(), n, "intensity");
  check_attribute(labels.size(), n, "label");
  check_attribute(colors.size(), n, "rgb");
  check_attribute(scans.size(), n, "scan");
  pcl::PCLPointCloud2 cloud;
  using F = pcl::PCLPointField;
  for (const char* axis : {"x", "y", "z"}) add_field(cloud, axis, F::FLOAT32, 4);
  if (!intensity.empty()) add_field(cloud, "intensity", F::FLOAT32, 4);
  if (!colors.empty()) add_field(cloud, "rgb", F::FLOAT32, 4);
  if (!labels.empty()) add_field(cloud, "label", F::UINT32, 4);
  if (!scans.empty()) add_field(cloud, "scan", F::UINT32, 4);
  cloud.width = static_cast<uint32_t>(n);
  cloud.height = 1;
  cloud.is_dense = true;
  cloud.row_step = cloud.point_step * cloud.width;
  cloud.data.resize(static_cast<size_t>(cloud.row_step));
  for (size_t p = 0; p < n; ++p) {
    size_t f = 0;
    for (int a = 0; a < 3; ++a) put(cloud, p, cloud.fields[f++].offset, xyz[p][static_cast<size_t>(a)]);
    if (!intensity.empty()) put(cloud, p, cloud.fields[f++].offset, intensity[p]);
    if (!colors.empty()) put(cloud, p, cloud.fields[f++].offset, pack_rgb(colors[p]));
    if (!labels.empty()) put(cloud, p, cloud.fields[f++].offset, static_cast<uint32_t>(labels[p]));
    if (!scans.empty()) put(cloud, p, cloud.fields[f++].offset, scans[p]);
  }
  return cloud;
}

// What PCL parsed must hold every point it claims, and every field we read
// must lie inside a point (a header PCL read differently from us once did
// not: tests/fuzz/corpus/fuzz_pcd/regression-heap-overflow-*).
void check_layout(const pcl::PCLPointCloud2& cloud, const fs::path& file) {
  const size_t points = static_cast<size_t>(cloud.width) * cloud.height;
  if (cloud.point_step == 0 || points > cloud.data.size() / cloud.point_step)
    throw DataError(file, "the parsed cloud holds fewer bytes than its " + std::to_string(points) + " points need");
  for (const auto& f : cloud.fields) {
    const size_t bytes = pcl::getFieldSize(f.datatype) * std::max<size_t>(f.count, 1);
    if (bytes == 0 || f.offset > cloud.point_step || bytes > cloud.point_step - f.offset)
      throw DataError(file, "field '" + f.name + "' lies outside its point");
  }
}

PointCloud from_pcl(const pcl::PCLPointCloud2& cloud, const fs::path& file) {
  check_layout(cloud, file);
  const auto *x = find_field(cloud, "x"), *y = find_field(cloud, "y"), *z = find_field(cloud, "z");
  if (!x || !y || !z) throw DataError(file, "cloud has no x, y, z fields");
  for (const auto* f : {x, y, z})
    if (f->datatype != pcl::PCLPointField::FLOAT32) throw DataError(file, "x, y, z must be float32");
  const size_t n = static_cast<size_t>(cloud.width) * cloud.height;
  PointCloud out;
  out.positions.resize(n);
  for (size_t p = 0; p < n; ++p) out.positions[p] = {get<float>(cloud, p, *x), get<float>(cloud, p, *y), get<float>(cloud, p, *z)};
  if (const auto* f = find_field(cloud, "intensity"); f && f->datatype == pcl::PCLPointField::FLOAT32) {
    out.intensity.resize(n);
    for (size_t p = 0; p < n; ++p) out.intensity[p] = get<float>(cloud, p, *f);
  }
  const auto* rgb = find_field(cloud, "rgb");
  if (!rgb) rgb = find_field(cloud, "rgba");
  if (rgb && pcl::getFieldSize(rgb->datatype) != 4) throw DataError(file, "field '" + rgb->name + "' is not 4 bytes");
  if (rgb) {
    out.colors.resize(n);
    for (size_t p = 0; p < n; ++p) out.colors[p] = unpack_rgb(get<float>(cloud, p, *rgb));
  }
  if (const auto* f = find_field(cloud, "label")) {
    if (f->datatype != pcl::PCLPointField::UINT8 && f->datatype != pcl::PCLPointField::UINT16 &&
        f->datatype != pcl::PCLPointField::UINT32 && f->datatype != pcl::PCLPointField::INT32)
      throw DataError(file, "field 'label' is not an unsigned 8-, 16- or 32-bit integer");
    out.labels.resize(n);
    for (size_t p = 0; p < n; ++p) {
      uint32_t l = f->datatype == pcl::PCLPointField::UINT16 ? get<uint16_t>(cloud, p, *f)
                   : f->datatype == pcl::PCLPointField::UINT8 ? get<uint8_t>(cloud, p, *f)
                                                               : get<uint32_t>(cloud, p, *f);
      if (l > 0xFFFF) throw DataError(file, "point " + std::to_string(p) + ": label " + std::to_string(l) + " exceeds 65535");
      out.labels[p] = static_cast<uint16_t>(l);
    }
  }
  if (const auto* f = find_field(cloud, "scan"); f && f->datatype == pcl::PCLPointField::UINT32) {
    out.source_scan.resize(n);
    for (size_t p = 0; p < n; ++p) out.source_scan[p] = get<uint32_t>(cloud, p, *f);
  }
  for (size_t p = 0; p < n; ++p)
    for (float c : out.positions[p])
      if (!std::isfinite(c)) throw DataError(file, "point " + std::to_string(p) + " has a NaN or infinite coordinate");
  return out;
}

bool is_pcd(const fs::path& file) { return file.extension() == ".pcd"; }

void require_extension(const fs::path& file) {
  if (file.extension() != ".ply" && file.extension() != ".pcd")
    throw DataError(file, "unknown cloud format (expected .ply or .pcd)");
}

}  // namespace

PointCloud read_point_cloud(const fs::path& file) {
  require_extension(file);
  if (!fs::exists(file)) throw DataError(file, "file does not exist");
  is_pcd(file) ? check_pcd_header(file) : check_ply_header(file, /*mesh=*/false);
  pcl::PCLPointCloud2 cloud;
  const QuietPcl quiet;
  int rc = -1;
  try {
    rc = is_pcd(file) ? pcl::io::loadPCDFile(file.string(), cloud) : pcl::io::loadPLYFile(file.string(), cloud);
  } catch (const std::exception& e) {  // PCL throws std::length_error and others for some bodies (fuzz_pcd)
    throw DataError(file, std::string("PCL could not parse the file: ") + e.what());
  }
  if (rc < 0) throw DataError(file, "PCL could not parse the file");
  return from_pcl(cloud, file);
}

void write_point_cloud(const fs::path& file, const PointCloud& c) {
  require_extension(file);
  const pcl::PCLPointCloud2 cloud = to_pcl(c.positions, c.intensity, c.labels, c.colors, c.source_scan);
  write_file_atomically(file, [&](const fs::path& tmp) {
    int rc = is_pcd(file) ? pcl::PCDWriter().writeBinary(tmp.string(), cloud)
                          : pcl::PLYWriter().writeBinary(tmp.string(), cloud, Eigen::Vector4f::Zero(),
                                                         Eigen::Quaternionf::Identity(), /*use_camera=*/false);
    if (rc < 0) throw DataError(file, "PCL could not write the file");
  });
}

TriangleMesh read_mesh(const fs::path& file) {
  if (file.extension() != ".ply") throw DataError(file, "meshes are read from .ply files");
  if (!fs::exists(file)) throw DataError(file, "file does not exist");
  check_ply_header(file, /*mesh=*/true);
  pcl::PolygonMesh mesh;
  const QuietPcl quiet;
  int rc = -1;
  try {
    rc = pcl::io::loadPLYFile(file.string(), mesh);
  } catch (const std::exception& e) {
    throw DataError(file, std::string("PCL could not parse the mesh: ") + e.what());
  }
  if (rc < 0) throw DataError(file, "PCL could not parse the mesh");
  PointCloud vertices = from_pcl(mesh.cloud, file);
  TriangleMesh out;
  out.vertices = std::move(vertices.positions);
  out.vertex_colors = std::move(vertices.colors);
  out.vertex_labels = std::move(vertices.labels);
  out.faces.reserve(mesh.polygons.size());
  for (size_t f = 0; f < mesh.polygons.size(); ++f) {
    const auto& v = mesh.polygons[f].vertices;
    if (v.size() != 3) throw DataError(file, "face " + std::to_string(f) + " is not a triangle");
    for (auto index : v)
      if (index < 0 || static_cast<size_t>(index) >= out.vertices.size()) throw DataError(file, "face " + std::to_string(f) + " refers to a missing vertex");
    out.faces.push_back({static_cast<uint32_t>(v[0]), static_cast<uint32_t>(v[1]), static_cast<uint32_t>(v[2])});
  }
  return out;
}

void write_mesh(const fs::path& file, const TriangleMesh& m) {
  if (file.extension() != ".ply") throw DataError(file, "meshes are written as .ply files");
  pcl::PolygonMesh mesh;
  mesh.cloud = to_pcl(m.vertices, {}, m.vertex_labels, m.vertex_colors);
  mesh.polygons.resize(m.faces.size());
  for (size_t f = 0; f < m.faces.size(); ++f) for (uint32_t index : m.faces[f]) mesh.polygons[f].vertices.push_back(static_cast<pcl::index_t>(index));
  write_file_atomically(file, [&](const fs::path& tmp) {
    if (pcl::io::savePLYFileBinary(tmp.string(), mesh) < 0) throw DataError(file, "PCL could not write the mesh");
  });
}

}  // namespace wildocc
