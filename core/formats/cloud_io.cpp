#include "core/formats/cloud_io.h"

#include <pcl/PCLPointCloud2.h>
#include <pcl/PolygonMesh.h>
#include <pcl/common/io.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include "core/common/atomic_file.h"
#include "core/common/error.h"
#include "core/formats/pcd_reader.h"
#include "core/formats/ply_reader.h"
#include "core/formats/point_table.h"

namespace wildocc {
namespace fs = std::filesystem;

namespace {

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

float pack_rgb(const Rgb& c) {
  const uint32_t packed = (static_cast<uint32_t>(c[0]) << 16) | (static_cast<uint32_t>(c[1]) << 8) | c[2];
  float f;
  std::memcpy(&f, &packed, sizeof f);
  return f;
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

bool is_pcd(const fs::path& file) { return file.extension() == ".pcd"; }

void require_extension(const fs::path& file) {
  if (file.extension() != ".ply" && file.extension() != ".pcd")
    throw DataError(file, "unknown cloud format (expected .ply or .pcd)");
}

}  // namespace

PointCloud read_point_cloud(const fs::path& file) {
  require_extension(file);
  if (!fs::exists(file)) throw DataError(file, "file does not exist");
  return cloud_from_table(is_pcd(file) ? read_pcd(file) : read_ply(file, /*with_faces=*/false).vertices, file);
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
  PlyContents ply = read_ply(file, /*with_faces=*/true);
  PointCloud vertices = cloud_from_table(ply.vertices, file);
  TriangleMesh out;
  out.vertices = std::move(vertices.positions);
  out.vertex_colors = std::move(vertices.colors);
  out.vertex_labels = std::move(vertices.labels);
  out.faces = std::move(ply.faces);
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
