#include "core/formats/cloud_io.h"

#include <algorithm>
#include <bit>
#include <climits>
#include <cstdint>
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

// The writers are the project's own, like the readers (docs/reliability.md):
// PCL's PCDWriter / PLYWriter were the only reason core linked libpcl_io, which
// brings 29 VTK libraries with it — 144 shared libraries, 53 MB of RSS and
// 70–80 ms before `wildocc --version` printed anything, and VTK in every
// `import wildocc` (issue 40). The files are what PCL wrote, less its
// obj_info lines: PLY's standard x y z, red green blue and list faces, which
// CloudCompare, MeshLab and Open3D open, and PCD's packed float rgb.

void check_attribute(size_t attribute_size, size_t n, const char* name) {
  if (attribute_size != 0 && attribute_size != n)
    throw Error(std::string("cloud attribute '") + name + "' has " + std::to_string(attribute_size) +
                " entries for " + std::to_string(n) + " points");
}

float pack_rgb(const Rgb& c) {
  const uint32_t packed = (static_cast<uint32_t>(c[0]) << 16) | (static_cast<uint32_t>(c[1]) << 8) | c[2];
  float f;
  std::memcpy(&f, &packed, sizeof f);
  return f;
}

// One property of a binary record: its PLY type name, its PCD TYPE letter and
// SIZE, and where it sits in the record.
struct Field {
  std::string name;
  const char* ply_type;
  char pcd_type;
  uint32_t size;
  uint32_t offset;
};

// Little-endian records, one per point, filled attribute by attribute; the
// header of either format is written from `fields`.
struct Records {
  std::vector<Field> fields;
  uint32_t stride = 0;
  size_t count = 0;
  std::string bytes;

  void add(std::string name, const char* ply_type, char pcd_type, uint32_t size) {
    fields.push_back({std::move(name), ply_type, pcd_type, size, stride});
    stride += size;
  }
  void allocate(size_t n) {
    count = n;
    bytes.assign(n * stride, '\0');
  }
  template <typename T>
  void put(size_t record, const Field& f, T value) {
    static_assert(std::endian::native == std::endian::little, "the binary formats are written little-endian");
    std::memcpy(bytes.data() + record * stride + f.offset, &value, sizeof(T));
  }
};

enum class CloudFormat { Ply, Pcd };

Records point_records(const std::vector<std::array<float, 3>>& xyz, const std::vector<float>& intensity,
                      const std::vector<uint16_t>& labels, const std::vector<Rgb>& colors,
                      const std::vector<uint32_t>& scans, CloudFormat format) {
  const size_t n = xyz.size();
  check_attribute(intensity.size(), n, "intensity");
  check_attribute(labels.size(), n, "label");
  check_attribute(colors.size(), n, "rgb");
  check_attribute(scans.size(), n, "scan");
  Records r;
  for (const char* axis : {"x", "y", "z"}) r.add(axis, "float", 'F', 4);
  if (!intensity.empty()) r.add("intensity", "float", 'F', 4);
  const bool ply = format == CloudFormat::Ply;
  if (!colors.empty()) {
    if (ply)
      for (const char* channel : {"red", "green", "blue"}) r.add(channel, "uchar", 'U', 1);
    else
      r.add("rgb", "float", 'F', 4);
  }
  if (!labels.empty()) r.add("label", "uint", 'U', 4);
  if (!scans.empty()) r.add("scan", "uint", 'U', 4);
  r.allocate(n);
  for (size_t p = 0; p < n; ++p) {
    size_t f = 0;
    for (size_t a = 0; a < 3; ++a) r.put(p, r.fields[f++], xyz[p][a]);
    if (!intensity.empty()) r.put(p, r.fields[f++], intensity[p]);
    if (!colors.empty()) {
      if (ply)
        for (size_t c = 0; c < 3; ++c) r.put(p, r.fields[f++], colors[p][c]);
      else
        r.put(p, r.fields[f++], pack_rgb(colors[p]));
    }
    if (!labels.empty()) r.put(p, r.fields[f++], static_cast<uint32_t>(labels[p]));
    if (!scans.empty()) r.put(p, r.fields[f++], scans[p]);
  }
  return r;
}

std::string ply_header(const Records& vertices, const std::vector<std::array<uint32_t, 3>>* faces) {
  std::ostringstream h;
  h << "ply\nformat binary_little_endian 1.0\ncomment WildOcc Studio\nelement vertex " << vertices.count << "\n";
  for (const Field& f : vertices.fields) h << "property " << f.ply_type << " " << f.name << "\n";
  if (faces) h << "element face " << faces->size() << "\nproperty list uchar int vertex_indices\n";
  h << "end_header\n";
  return h.str();
}

std::string ply_faces(const std::vector<std::array<uint32_t, 3>>& faces) {
  constexpr size_t kFaceBytes = 1 + 3 * 4;
  std::string bytes(faces.size() * kFaceBytes, '\0');
  for (size_t f = 0; f < faces.size(); ++f) {
    char* out = bytes.data() + f * kFaceBytes;
    out[0] = 3;
    for (size_t c = 0; c < 3; ++c) {
      const int32_t index = static_cast<int32_t>(faces[f][c]);
      std::memcpy(out + 1 + 4 * c, &index, 4);
    }
  }
  return bytes;
}

std::string pcd_header(const Records& r) {
  std::ostringstream h;
  h << "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS";
  for (const Field& f : r.fields) h << " " << f.name;
  h << "\nSIZE";
  for (const Field& f : r.fields) h << " " << f.size;
  h << "\nTYPE";
  for (const Field& f : r.fields) h << " " << f.pcd_type;
  h << "\nCOUNT";
  for (size_t f = 0; f < r.fields.size(); ++f) h << " 1";
  h << "\nWIDTH " << r.count << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << r.count << "\nDATA binary\n";
  return h.str();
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
  const CloudFormat format = is_pcd(file) ? CloudFormat::Pcd : CloudFormat::Ply;
  Records r = point_records(c.positions, c.intensity, c.labels, c.colors, c.source_scan, format);
  std::string bytes = format == CloudFormat::Pcd ? pcd_header(r) : ply_header(r, nullptr);
  bytes += r.bytes;
  write_file_atomically(file, bytes);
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
  for (const auto& face : m.faces)
    for (uint32_t index : face)
      if (index >= m.vertices.size() || index > uint32_t(INT32_MAX))
        throw Error("mesh face refers to vertex " + std::to_string(index) + " of " + std::to_string(m.vertices.size()));
  const Records vertices = point_records(m.vertices, {}, m.vertex_labels, m.vertex_colors, {}, CloudFormat::Ply);
  write_file_atomically(file, ply_header(vertices, &m.faces) + vertices.bytes + ply_faces(m.faces));
}

}  // namespace wildocc
