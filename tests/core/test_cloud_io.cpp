// PLY and PCD clouds and PLY meshes: written by the project's own writers
// (core/formats/cloud_io) and read back intact by its own readers
// (ply_reader, pcd_reader) and by PCL's, the files other tools open; the
// readers also read every encoding PCL and hand-made files use, and refuse
// malformed ones with a message naming the problem.
#include <QtTest/QtTest>

#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/PolygonMesh.h>
#include <pcl/conversions.h>
#include <pcl/point_types.h>

#include <bit>
#include <cstring>

#include "core/formats/cloud_io.h"
#include "tests/support/test_support.h"

using namespace wildocc;
namespace fs = std::filesystem;

namespace {

// `value` as its bytes, most significant first.
template <typename T>
std::string big_endian(T value) {
  std::string bytes(sizeof value, '\0');
  std::memcpy(bytes.data(), &value, sizeof value);
  if constexpr (std::endian::native == std::endian::little) std::reverse(bytes.begin(), bytes.end());
  return bytes;
}

template <typename T>
std::string little_endian(T value) {
  std::string bytes(sizeof value, '\0');
  std::memcpy(bytes.data(), &value, sizeof value);
  return bytes;
}

const std::string kXyzHeader = "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n";
const std::string kPcdXyz = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n";

}  // namespace

class TestCloudIo : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;
  fs::path path(const std::string& name) { return fs::path(tmp_.path().toStdString()) / name; }

  static PointCloud sample_cloud() {
    PointCloud c;
    for (int i = 0; i < 50; ++i) {
      c.positions.push_back({0.1f * i, -0.2f * i, 1.5f});
      c.intensity.push_back(0.001f * i);
      c.labels.push_back(static_cast<uint16_t>(i % 5 == 0 ? 19 : 3));
      c.colors.push_back({static_cast<uint8_t>(i), 100, static_cast<uint8_t>(200 - i)});
      c.source_scan.push_back(static_cast<uint32_t>(1000 + i / 7));
    }
    return c;
  }

  // Values an ASCII writer keeps exactly (multiples of 1/4).
  static pcl::PointCloud<pcl::PointXYZRGBL> pcl_sample() {
    pcl::PointCloud<pcl::PointXYZRGBL> c;
    for (int i = 0; i < 40; ++i) {
      pcl::PointXYZRGBL p;
      p.x = 0.25f * i, p.y = -0.5f * i, p.z = 1.75f;
      p.r = static_cast<uint8_t>(i), p.g = 200, p.b = static_cast<uint8_t>(255 - i), p.a = 255;
      p.label = static_cast<uint32_t>(i % 3 == 0 ? 19 : 3);
      c.push_back(p);
    }
    return c;
  }

  void expect_pcl_sample(const PointCloud& r, const pcl::PointCloud<pcl::PointXYZRGBL>& c, const std::string& what) {
    QVERIFY2(r.size() == c.size(), what.c_str());
    QVERIFY2(r.colors.size() == c.size() && r.labels.size() == c.size(), what.c_str());
    for (size_t i = 0; i < c.size(); ++i) {
      const auto& p = c[i];
      const bool same = r.positions[i] == std::array<float, 3>{p.x, p.y, p.z} && r.colors[i] == Rgb{p.r, p.g, p.b} &&
                        r.labels[i] == p.label;
      if (!same) QFAIL((what + ": point " + std::to_string(i) + " differs").c_str());
    }
  }

  void expect_refused(const std::string& name, const std::string& bytes, const std::string& text) {
    test::write_bytes(path(name), bytes);
    WILDOCC_EXPECT_DATA_ERROR(read_point_cloud(path(name)), text);
  }

 private slots:
  void clouds_round_trip_through_ply_and_pcd() {
    const PointCloud c = sample_cloud();
    for (const char* name : {"c.ply", "c.pcd"}) {
      write_point_cloud(path(name), c);
      const PointCloud r = read_point_cloud(path(name));
      QCOMPARE(r.positions, c.positions);
      QCOMPARE(r.intensity, c.intensity);
      QCOMPARE(r.labels, c.labels);
      QCOMPARE(r.colors, c.colors);
      QCOMPARE(r.source_scan, c.source_scan);
    }
    QVERIFY(test::read_bytes(path("c.ply")).starts_with("ply\nformat binary_little_endian"));
  }

  void meshes_round_trip_through_ply() {
    TriangleMesh m;
    m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    m.faces = {{0, 1, 2}, {0, 1, 3}, {1, 2, 3}};
    m.vertex_colors = {{255, 0, 0}, {0, 255, 0}, {0, 0, 255}, {9, 9, 9}};
    write_mesh(path("m.ply"), m);
    const TriangleMesh r = read_mesh(path("m.ply"));
    QCOMPARE(r.vertices, m.vertices);
    QCOMPARE(r.faces, m.faces);
    QCOMPARE(r.vertex_colors, m.vertex_colors);
  }

  // What the project writes is what PCL reads (as CloudCompare, MeshLab and
  // Open3D do): every attribute of a cloud, through PLY and PCD, and a mesh's
  // vertices, colours and faces.
  void pcl_reads_what_the_writers_write() {
    const PointCloud c = sample_cloud();
    for (const char* name : {"p.ply", "p.pcd"}) {
      write_point_cloud(path(name), c);
      pcl::PointCloud<pcl::PointXYZRGBL> read;
      const int rc = std::string(name).ends_with(".pcd") ? pcl::io::loadPCDFile(path(name).string(), read)
                                                          : pcl::io::loadPLYFile(path(name).string(), read);
      QCOMPARE(rc, 0);
      QCOMPARE(read.size(), c.size());
      for (size_t i = 0; i < c.size(); ++i) {
        const auto& p = read[i];
        const bool same = c.positions[i] == std::array<float, 3>{p.x, p.y, p.z} && c.colors[i] == Rgb{p.r, p.g, p.b} &&
                          p.label == c.labels[i];
        if (!same) QFAIL((std::string(name) + ": point " + std::to_string(i) + " differs in PCL's reading").c_str());
      }
    }
    TriangleMesh m;
    m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    m.faces = {{0, 1, 2}, {0, 1, 3}, {1, 2, 3}};
    m.vertex_colors = {{255, 0, 0}, {0, 255, 0}, {0, 0, 255}, {9, 9, 9}};
    write_mesh(path("pm.ply"), m);
    pcl::PolygonMesh mesh;
    QCOMPARE(pcl::io::loadPLYFile(path("pm.ply").string(), mesh), 0);
    pcl::PointCloud<pcl::PointXYZRGB> vertices;
    pcl::fromPCLPointCloud2(mesh.cloud, vertices);
    QCOMPARE(vertices.size(), m.vertices.size());
    for (size_t v = 0; v < m.vertices.size(); ++v) {
      QCOMPARE((std::array<float, 3>{vertices[v].x, vertices[v].y, vertices[v].z}), m.vertices[v]);
      QCOMPARE((Rgb{vertices[v].r, vertices[v].g, vertices[v].b}), m.vertex_colors[v]);
    }
    QCOMPARE(mesh.polygons.size(), m.faces.size());
    for (size_t f = 0; f < m.faces.size(); ++f)
      QCOMPARE((std::array<uint32_t, 3>{static_cast<uint32_t>(mesh.polygons[f].vertices[0]), static_cast<uint32_t>(mesh.polygons[f].vertices[1]),
                                        static_cast<uint32_t>(mesh.polygons[f].vertices[2])}),
               m.faces[f]);
  }

  void a_face_past_the_vertices_is_refused() {
    TriangleMesh m;
    m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    m.faces = {{0, 1, 3}};
    bool refused = false;
    try {
      write_mesh(path("bad.ply"), m);
    } catch (const Error& e) {
      refused = std::string(e.what()).find("vertex 3 of 3") != std::string::npos;
    }
    QVERIFY(refused);
    QVERIFY(!fs::exists(path("bad.ply")));
  }

  // PCL writes PCD as ASCII, binary and LZF-compressed binary, PLY as ASCII
  // and binary: each reads back to the points PCL was given.
  void reads_every_encoding_pcl_writes() {
    const auto c = pcl_sample();
    pcl::PCDWriter pcd;
    QCOMPARE(pcd.writeASCII(path("a.pcd").string(), c), 0);
    QCOMPARE(pcd.writeBinary(path("b.pcd").string(), c), 0);
    QCOMPARE(pcd.writeBinaryCompressed(path("z.pcd").string(), c), 0);
    QCOMPARE(pcl::io::savePLYFileASCII(path("a.ply").string(), c), 0);
    QCOMPARE(pcl::io::savePLYFileBinary(path("b.ply").string(), c), 0);
    QVERIFY(test::read_bytes(path("z.pcd")).find("DATA binary_compressed\n") != std::string::npos);
    for (const char* name : {"a.pcd", "b.pcd", "z.pcd", "a.ply", "b.ply"}) expect_pcl_sample(read_point_cloud(path(name)), c, name);
  }

  // A big-endian PLY with double coordinates, 16-bit labels and a trailing
  // element of lists (read past), as other tools write them.
  void reads_big_endian_ply_with_other_types() {
    std::string file =
        "ply\nformat binary_big_endian 1.0\ncomment by hand\nelement vertex 2\nproperty double x\nproperty double y\n"
        "property double z\nproperty ushort label\nproperty int scan\nelement extra 1\nproperty list uchar short values\nend_header\n";
    file += big_endian(1.5) + big_endian(-2.0) + big_endian(3.25) + big_endian<uint16_t>(300) + big_endian<int32_t>(7);
    file += big_endian(-1.0) + big_endian(0.0) + big_endian(1e3) + big_endian<uint16_t>(65535) + big_endian<int32_t>(0);
    file += std::string(1, '\2') + big_endian<int16_t>(5) + big_endian<int16_t>(6);
    test::write_bytes(path("be.ply"), file);
    const PointCloud r = read_point_cloud(path("be.ply"));
    QCOMPARE(r.positions, (std::vector<std::array<float, 3>>{{1.5f, -2.0f, 3.25f}, {-1.0f, 0.0f, 1000.0f}}));
    QCOMPARE(r.labels, (std::vector<uint16_t>{300, 65535}));
    QCOMPARE(r.source_scan, (std::vector<uint32_t>{7, 0}));
    QVERIFY(r.colors.empty() && r.intensity.empty());
  }

  // An ASCII mesh whose faces carry another property and whose file has one
  // more element after them; as a cloud its faces are read past.
  void reads_ascii_ply_meshes_with_extra_properties() {
    test::write_bytes(path("a.ply"),
                      "ply\r\nformat ascii 1.0\r\nobj_info Generated by hand\r\nelement vertex 3\r\nproperty float x\r\n"
                      "property float y\r\nproperty float z\r\nproperty float red\r\nproperty float green\r\nproperty float blue\r\n"
                      "element face 1\r\nproperty list uchar uint vertex_indices\r\nproperty uchar flags\r\n"
                      "element extra 2\r\nproperty list int float stuff\r\nend_header\r\n"
                      "0 0 0 1 0 0\r\n1 0 0 0 1 0\r\n0 1 0 0 0 0.5\r\n3 2 1 0 7\r\n2 1.5 2.5\r\n0\r\n");
    const TriangleMesh m = read_mesh(path("a.ply"));
    QCOMPARE(m.vertices.size(), size_t(3));
    QCOMPARE(m.faces, (std::vector<std::array<uint32_t, 3>>{{2, 1, 0}}));
    QCOMPARE(m.vertex_colors, (std::vector<Rgb>{{255, 0, 0}, {0, 255, 0}, {0, 0, 128}}));
    QCOMPARE(read_point_cloud(path("a.ply")).size(), size_t(3));
  }

  // A PCD with a padding field, a 3-value field the project does not read, and
  // an rgb field written as a float (older PCL) next to one written as bits.
  void reads_pcd_with_padding_and_multi_value_fields() {
    test::write_bytes(path("p.pcd"),
                      "# .PCD v.7\nVERSION .7\nFIELDS x y z _ normal rgb\nSIZE 4 4 4 1 4 4\nTYPE F F F U F F\nCOUNT 1 1 1 4 3 1\n"
                      "WIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n"
                      "1 2 3 0 0 0 0 0 0 1 16711680\n4 5 6 0 0 0 0 0 1 0 65280\n");
    const PointCloud r = read_point_cloud(path("p.pcd"));
    QCOMPARE(r.positions, (std::vector<std::array<float, 3>>{{1, 2, 3}, {4, 5, 6}}));
    QCOMPARE(r.colors, (std::vector<Rgb>{{255, 0, 0}, {0, 255, 0}}));
    std::string binary = "VERSION 0.7\nFIELDS x y z _ rgb\nSIZE 4 4 4 1 4\nTYPE F F F U U\nCOUNT 1 1 1 4 1\nWIDTH 1\nHEIGHT 1\nDATA binary\n";
    binary += little_endian(1.0f) + little_endian(2.0f) + little_endian(3.0f) + std::string(4, '\0') + little_endian<uint32_t>(0x0000FF);
    test::write_bytes(path("q.pcd"), binary);
    QCOMPARE(read_point_cloud(path("q.pcd")).colors, (std::vector<Rgb>{{0, 0, 255}}));
  }

  void rejects_bad_cloud_files() {
    WILDOCC_EXPECT_DATA_ERROR(read_point_cloud(path("absent.ply")), "absent.ply: file does not exist");
    WILDOCC_EXPECT_DATA_ERROR(read_point_cloud(path("x.xyz")), "unknown cloud format");
    expect_refused("junk.pcd", "this is not a pcd\n", "junk.pcd: PCD header: unknown line");
    expect_refused("junk.ply", "plyx\n", "not a PLY file");
    expect_refused("long.ply", "ply\ncomment " + std::string(5000, 'a') + "\n", "header line longer than 4096 bytes");
    expect_refused("noend.ply", kXyzHeader, "PLY header has no end_header");
    expect_refused("noaxis.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n1\n", "cloud has no x, y, z fields");
    expect_refused("list.ply", kXyzHeader + "property list uchar int i\nend_header\n0 0 0 0\n", "the vertex element has a list property");
    expect_refused("twice.ply", kXyzHeader + "property float x\nend_header\n0 0 0 0\n", "vertex property 'x' twice");
    expect_refused("word.ply", kXyzHeader + "end_header\n0 zero 0\n", "'zero' is not a fitting number");
    expect_refused("short.ply", kXyzHeader + "end_header\n0 0\n", "PLY body ends inside element 'vertex' 0 of 1");
    expect_refused("more.ply", kXyzHeader + "end_header\n0 0 0 9\n", "PLY body has values after its last element");
    expect_refused("nan.ply", kXyzHeader + "end_header\n0 nan 0\n", "point 0 has a NaN or infinite coordinate");
    expect_refused("label.ply", kXyzHeader + "property int label\nend_header\n0 0 0 -1\n", "label -1 is outside 0..65535");
    expect_refused("flabel.ply", kXyzHeader + "property float label\nend_header\n0 0 0 1\n", "field 'label' is not an integer");
    expect_refused("red.ply", kXyzHeader + "property uchar red\nend_header\n0 0 0 1\n", "colour needs all of red, green and blue");
    expect_refused("uchar.ply", kXyzHeader + "property uchar label\nend_header\n0 0 0 256\n", "'256' is not a fitting number");
    const std::string binary_header = "ply\nformat binary_little_endian 1.0\nelement vertex 1000\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
    expect_refused("truncated.ply", binary_header + std::string(12, '\0'), "PLY body is 12 bytes, shorter than its 1000 vertices of 12 bytes");
    expect_refused("huge.ply", "ply\nformat ascii 1.0\nelement vertex 4294967296\nproperty float x\nend_header\n", "bad element line");
  }

  void rejects_bad_mesh_files() {
    const std::string header = kXyzHeader + "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n";
    const auto refused = [&](const std::string& name, const std::string& bytes, const std::string& text) {
      test::write_bytes(path(name), bytes);
      WILDOCC_EXPECT_DATA_ERROR(read_mesh(path(name)), text);
    };
    refused("quad.ply", header + "4 0 0 0 0\n", "face 0 is not a triangle");
    refused("missing.ply", header + "3 0 0 1\n", "face 0 refers to a missing vertex");
    refused("negative.ply", header + "3 0 0 -1\n", "face 0 refers to a missing vertex");
    refused("nolist.ply", kXyzHeader + "element face 1\nproperty int vertex_indices\nend_header\n0 0 0\n0\n",
            "the face element has no vertex_indices list");
    refused("longlist.ply", kXyzHeader + "element face 1\nproperty list int int vertex_indices\nend_header\n0 0 0\n70000 1\n",
            "list length 70000 is outside 0..65536");
    refused("cloud.pcd", kPcdXyz + "WIDTH 1\nHEIGHT 1\nDATA ascii\n0 0 0\n", "meshes are read from .ply files");
  }

  void rejects_bad_pcd_bodies() {
    const auto points = [](int n) { return "WIDTH " + std::to_string(n) + "\nHEIGHT 1\n"; };
    expect_refused("twice.pcd", "FIELDS x y x\nSIZE 4 4 4\nTYPE F F F\n" + points(1) + "DATA ascii\n0 0 0\n", "field x twice");
    expect_refused("f2.pcd", "FIELDS x y z\nSIZE 4 4 2\nTYPE F F F\n" + points(1) + "DATA ascii\n0 0 0\n", "field z has a bad SIZE or TYPE");
    expect_refused("points.pcd", kPcdXyz + points(2) + "POINTS 3\nDATA ascii\n", "POINTS is not WIDTH × HEIGHT");
    expect_refused("nodata.pcd", kPcdXyz + points(1), "PCD header has no DATA line");
    expect_refused("short.pcd", kPcdXyz + points(1000) + "DATA binary\n" + std::string(24, '\0'),
                   "PCD body is 24 bytes, shorter than its 1000 points of 12 bytes");
    expect_refused("ascii.pcd", kPcdXyz + points(2) + "DATA ascii\n1 2 3\n4 5\n", "PCD body ends inside point 1 of 2");
    expect_refused("tiny.pcd", kPcdXyz + points(100000) + "DATA ascii\n1 2 3\n", "too short for its 100000 points");
    const std::string compressed = kPcdXyz + points(100) + "DATA binary_compressed\n";
    expect_refused("lie.pcd", compressed + little_endian<uint32_t>(4) + little_endian<uint32_t>(13), "unpacks to 13 bytes, not the 1200");
    expect_refused("ratio.pcd", compressed + little_endian<uint32_t>(4) + little_endian<uint32_t>(1200) + "abcd",
                   "claims more than LZF can unpack");
    expect_refused("cut.pcd", compressed + little_endian<uint32_t>(400) + little_endian<uint32_t>(1200) + "abcd",
                   "shorter than its 400 compressed bytes");
    // A 64-bit label past 2^63 (fuzz_pcd, F12): refused with its value, not cast to int64_t.
    expect_refused("label64.pcd",
                   "FIELDS x y z label\nSIZE 4 4 4 8\nTYPE F F F U\n" + points(1) + "DATA binary\n" + std::string(12, '\0') +
                       little_endian<uint64_t>(17217000000000000000ull),
                   "label 17217000000000000000 is outside 0..65535");
    // 20 bytes that are not LZF: a back reference before the start of the output.
    expect_refused("lzf.pcd", compressed + little_endian<uint32_t>(20) + little_endian<uint32_t>(1200) + std::string(20, '\xE0'),
                   "not valid LZF data");
  }
};

QTEST_APPLESS_MAIN(TestCloudIo)
#include "test_cloud_io.moc"
