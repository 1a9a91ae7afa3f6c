// Range-image normals of an organized scan: a flat ground and a wall give
// their planes' normals, turned toward the sensor; a return in front of a
// farther surface is not fitted across the depth jump; a scan that is not
// organized gives none.
#include <QtTest/QtTest>

#include <cmath>

#include "core/pipeline/range_normals.h"

using namespace wildocc;

namespace {
constexpr int kColumns = 1024, kBeams = 64;

// Beam 0 looks 22.5° up, beam 63 22.5° down; column c at azimuth 2π c / columns.
Eigen::Vector3d ray(int beam, int column) {
  const double elevation = (22.5 - 45.0 * beam / (kBeams - 1)) * M_PI / 180;
  const double azimuth = 2 * M_PI * column / kColumns;
  return {std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth), std::sin(elevation)};
}

// The ground z = -1.5 everywhere, and a wall x = 6 (facing the sensor) for
// azimuths within ±20° of +x, with a narrow board at x = 3 in front of the
// wall (three columns wide, around azimuth 0).
Scan scene_scan() {
  Scan scan;
  scan.record_count = kBeams * kColumns;
  for (int b = 0; b < kBeams; ++b)
    for (int c = 0; c < kColumns; ++c) {
      const Eigen::Vector3d d = ray(b, c);
      double t = 1e9;
      if (d.z() < -1e-6) t = -1.5 / d.z();
      const double azimuth = 360.0 * c / kColumns;
      if ((azimuth < 20 || azimuth > 340) && d.x() > 0) t = std::min(t, 6.0 / d.x());
      if ((c <= 1 || c == kColumns - 1) && d.x() > 0 && d.z() > -0.2) t = std::min(t, 3.0 / d.x());
      if (t > 40) continue;
      const Eigen::Vector3d p = t * d;
      scan.points.push_back({static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()), 1.0f});
      scan.record_index.push_back(static_cast<uint32_t>(b * kColumns + c));
    }
  return scan;
}

double degrees(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  return std::acos(std::clamp(static_cast<double>(a.normalized().dot(b.normalized())), -1.0, 1.0)) * 180 / M_PI;
}
}  // namespace

class TestRangeNormals : public QObject {
  Q_OBJECT
 private slots:
  void planes_give_their_normals_toward_the_sensor() {
    const Scan scan = scene_scan();
    std::vector<uint32_t> all(scan.points.size());
    for (size_t p = 0; p < all.size(); ++p) all[p] = static_cast<uint32_t>(p);
    const std::vector<Eigen::Vector3f> normals = range_image_normals(scan, all);
    size_t ground = 0, ground_fitted = 0, wall = 0, wall_fitted = 0;
    for (size_t p = 0; p < all.size(); ++p) {
      const LidarPoint& q = scan.points[p];
      const uint32_t column = scan.record_index[p] % kColumns;
      if (column <= 5 || column >= kColumns - 5) continue;  // the board and its edges
      if (q.x > 5.0f && std::abs(q.z + 1.5f) < 0.5f) continue;  // the corner of ground and wall: either plane
      if (normals[p].squaredNorm() == 0) {
        ground += std::abs(q.z + 1.5f) < 1e-3f;
        wall += std::abs(q.x - 6.0f) < 1e-3f && std::abs(q.z + 1.5f) > 0.3f;
        continue;
      }
      if (std::abs(q.z + 1.5f) < 1e-3f) {
        ++ground, ++ground_fitted;
        if (degrees(normals[p], {0, 0, 1}) > 1.0) QFAIL(qPrintable(QString("a ground normal %1° off").arg(degrees(normals[p], {0, 0, 1}))));
      } else if (std::abs(q.x - 6.0f) < 1e-3f && std::abs(q.z + 1.5f) > 0.3f) {
        ++wall, ++wall_fitted;
        if (degrees(normals[p], {-1, 0, 0}) > 1.0) QFAIL("a wall normal does not face the sensor");
      }
    }
    QVERIFY(ground > 1000 && wall > 100);
    QVERIFY2(ground_fitted > ground * 8 / 10, "most of the ground gets a normal");
    QVERIFY2(wall_fitted > wall * 8 / 10, "most of the wall gets a normal");
  }

  // The board's stencil reaches the wall 3 m behind it: fitted with those
  // points there is no plane; left out across the depth jump, the board's own.
  void a_board_before_a_wall_is_not_fitted_across_the_jump() {
    const Scan scan = scene_scan();
    std::vector<uint32_t> board;
    for (size_t p = 0; p < scan.points.size(); ++p)
      if (scan.record_index[p] % kColumns == 0 && std::abs(scan.points[p].x - 3.0f) < 1e-3f &&
          scan.points[p].z > -0.3f)
        board.push_back(static_cast<uint32_t>(p));
    QVERIFY(board.size() > 5);
    for (const Eigen::Vector3f& n : range_image_normals(scan, board)) {
      QVERIFY(n.squaredNorm() > 0.5f);
      QVERIFY(degrees(n, {-1, 0, 0}) < 1.0);
    }
  }

  void a_scan_that_is_not_organized_gives_none() {
    Scan scan = scene_scan();
    scan.record_count += 3;
    QCOMPARE(organized_beams(scan.record_count), 0);
    const auto normals = range_image_normals(scan, {0, 1, 2});
    for (const auto& n : normals) QCOMPARE(n.squaredNorm(), 0.0f);
  }
};

QTEST_APPLESS_MAIN(TestRangeNormals)
#include "test_range_normals.moc"
