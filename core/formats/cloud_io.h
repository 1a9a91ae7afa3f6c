#pragma once
// Point clouds and triangle meshes as PLY and PCD, the files CloudCompare,
// MeshLab and ParaView open. Written binary (little-endian PLY, binary PCD)
// and read by the project's own writers and readers (ply_reader, pcd_reader;
// the readers also take ASCII, big-endian PLY and binary_compressed PCD).
// Why not PCL's: cloud_io.cpp and docs/reliability.md.
#include <array>
#include <cstdint>
#include <filesystem>
#include <vector>

#include "core/ontology/ontology.h"

namespace wildocc {

// Optional attributes are empty or one per point.
struct PointCloud {
  std::vector<std::array<float, 3>> positions;
  std::vector<float> intensity;
  std::vector<uint16_t> labels;
  std::vector<Rgb> colors;
  std::vector<uint32_t> source_scan;  // "scan" property: which scan each point came from
  size_t size() const { return positions.size(); }
};

struct TriangleMesh {
  std::vector<std::array<float, 3>> vertices;
  std::vector<std::array<uint32_t, 3>> faces;
  std::vector<Rgb> vertex_colors;      // optional
  std::vector<uint16_t> vertex_labels; // optional
};

// By extension (.ply or .pcd). Throws DataError naming the file.
PointCloud read_point_cloud(const std::filesystem::path& file);
void write_point_cloud(const std::filesystem::path& file, const PointCloud& cloud);  // atomic, binary
TriangleMesh read_mesh(const std::filesystem::path& file);                          // .ply
void write_mesh(const std::filesystem::path& file, const TriangleMesh& mesh);      // atomic, binary .ply

}  // namespace wildocc
