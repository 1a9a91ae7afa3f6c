#include "core/pipeline/range_normals.h"

#include <Eigen/Eigenvalues>

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "core/pipeline/aggregate.h"
#include "core/rellis/sequence.h"

namespace wildocc {

namespace {
constexpr int kBeams = 64;
}  // namespace

int organized_beams(uint32_t record_count) {
  return record_count >= kBeams && record_count % kBeams == 0 ? kBeams : 0;
}

std::vector<Eigen::Vector3f> range_image_normals(const Scan& scan, const std::vector<uint32_t>& points) {
  std::vector<Eigen::Vector3f> normals(points.size(), Eigen::Vector3f::Zero());
  const int beams = organized_beams(scan.record_count);
  if (beams == 0 || scan.record_index.size() != scan.points.size()) return normals;
  const int columns = static_cast<int>(scan.record_count) / beams;
  // Record → point, -1 for a missing return.
  std::vector<int32_t> point_at(scan.record_count, -1);
  for (size_t p = 0; p < scan.points.size(); ++p) point_at[scan.record_index[p]] = static_cast<int32_t>(p);
  // Beams are ~0.7° apart, columns 360°/columns: this many columns span
  // about one beam step (4 at 2048 columns, 2 at 1024).
  // Columns either side: about two beam steps (8 at 2048 columns, 4 at 1024);
  // one step left the fit noisy (median 5.9° from the truth, bench_normals).
  const int half_width = std::max(1, static_cast<int>(std::lround(2 * columns * 0.7 / 360.0)));
  auto position = [&](int32_t p) {
    const LidarPoint& q = scan.points[static_cast<size_t>(p)];
    return Eigen::Vector3d(q.x, q.y, q.z);
  };
  for (size_t n = 0; n < points.size(); ++n) {
    const int32_t self = static_cast<int32_t>(points[n]);
    const uint32_t record = scan.record_index[static_cast<size_t>(self)];
    const int beam = static_cast<int>(record) / columns, column = static_cast<int>(record) % columns;
    const Eigen::Vector3d centre = position(self);
    const double range = centre.norm();
    // A neighbour farther in range than this is another surface behind or in
    // front. Ground seen far off has beams metres apart in range: 5 % of the
    // range kept 66 % of the points from a fit, 15 % 18 %.
    const double gate = 0.15 * range + 0.15;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
    int count = 0, beams_seen = 0;
    for (int b = std::max(0, beam - 1); b <= std::min(beams - 1, beam + 1); ++b) {
      const int before = count;
      for (int dc = -half_width; dc <= half_width; ++dc) {
        const int c = (column + dc + columns) % columns;  // columns wrap around the circle
        const int32_t p = point_at[static_cast<size_t>(b) * columns + c];
        if (p < 0) continue;
        const Eigen::Vector3d q = position(p);
        if (std::abs(q.norm() - range) > gate) continue;
        sum += q;
        outer += q * q.transpose();
        ++count;
      }
      beams_seen += count > before;
    }
    if (count < 5 || beams_seen < 2) continue;
    const Eigen::Vector3d mean = sum / count;
    const Eigen::Matrix3d covariance = outer / count - mean * mean.transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
    solver.computeDirect(covariance);
    const Eigen::Vector3d ev = solver.eigenvalues();
    // A line (one beam's points only) has no plane: the two larger spreads must both be there.
    if (!(ev[1] > 1e-3 * ev[2]) || !solver.eigenvectors().allFinite()) continue;
    // Only a clear plane: edges, corners and foliage are left to the k-NN
    // fit. Without this test 13 % of the normals were > 30° off the truth
    // (k-NN: 3.6 %); with it 1.4 %, 40 % of the points left to k-NN.
    if (!(ev[0] < 0.05 * ev[1])) continue;
    Eigen::Vector3d normal = solver.eigenvectors().col(0).normalized();
    if (normal.dot(-centre) < 0) normal = -normal;
    normals[n] = normal.cast<float>();
  }
  return normals;
}

std::vector<Eigen::Vector3f> window_range_normals(const Sequence& seq, const AggregatedCloud& cloud) {
  const size_t scans = cloud.last_scan - cloud.first_scan;
  std::vector<std::vector<uint32_t>> kept(scans);  // cloud points of each scan
  for (size_t i = 0; i < cloud.size(); ++i) kept[cloud.scan[i] - cloud.first_scan].push_back(static_cast<uint32_t>(i));
  std::vector<Eigen::Vector3f> normals(cloud.size(), Eigen::Vector3f::Zero());
  // Each scan writes only its own points' entries: the result does not depend on the schedule.
  tbb::parallel_for(size_t{0}, scans, [&](size_t s) {
    if (kept[s].empty()) return;
    const size_t index = cloud.first_scan + s;
    const Scan scan = seq.load_scan(index);
    std::vector<uint32_t> points(kept[s].size());
    for (size_t n = 0; n < points.size(); ++n) points[n] = cloud.point_in_scan[kept[s][n]];
    const std::vector<Eigen::Vector3f> local = range_image_normals(scan, points);
    const Eigen::Matrix3f rotation = seq.poses()[index].linear().cast<float>();
    for (size_t n = 0; n < points.size(); ++n) normals[kept[s][n]] = rotation * local[n];
  });
  return normals;
}

}  // namespace wildocc
