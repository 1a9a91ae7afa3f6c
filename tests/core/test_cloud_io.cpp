// PLY and PCD clouds and PLY meshes, written through PCL, read back intact.
#include <QtTest/QtTest>

#include "core/formats/cloud_io.h"
#include "tests/support/test_support.h"

using namespace wildocc;
namespace fs = std::filesystem;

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

  void rejects_bad_cloud_files() {
    WILDOCC_EXPECT_DATA_ERROR(read_point_cloud(path("absent.ply")), "absent.ply: file does not exist");
    WILDOCC_EXPECT_DATA_ERROR(read_point_cloud(path("x.xyz")), "unknown cloud format");
    test::write_bytes(path("junk.pcd"), "this is not a pcd\n");
    WILDOCC_EXPECT_DATA_ERROR(read_point_cloud(path("junk.pcd")), "junk.pcd");
  }
};

QTEST_APPLESS_MAIN(TestCloudIo)
#include "test_cloud_io.moc"
