#include "core/pipeline/reconstruct.h"

#include <open3d/geometry/KDTreeSearchParam.h>
#include <open3d/geometry/PointCloud.h>
#include <open3d/geometry/TriangleMesh.h>
#include <open3d/utility/Logging.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <fcntl.h>
#include <unistd.h>
#include <cstdio>

#include "core/common/error.h"
#include "core/pipeline/point_index.h"

namespace wildocc {

namespace {
using Clock = std::chrono::steady_clock;

// Open3D's PoissonRecon writes diagnostics ("Extract bad average roots: 4")
// straight to stdout, where they break the CLI's tables. Nothing else of ours
// writes to stdout while Poisson runs, so its stdout goes to /dev/null then.
class QuietStdout {
 public:
  QuietStdout() {
    std::fflush(stdout);
    saved_ = ::dup(STDOUT_FILENO);
    const int null = ::open("/dev/null", O_WRONLY);
    if (saved_ >= 0 && null >= 0) ::dup2(null, STDOUT_FILENO);
    if (null >= 0) ::close(null);
  }
  ~QuietStdout() {
    std::fflush(stdout);
    if (saved_ >= 0) {
      ::dup2(saved_, STDOUT_FILENO);
      ::close(saved_);
    }
  }
  QuietStdout(const QuietStdout&) = delete;
  QuietStdout& operator=(const QuietStdout&) = delete;

 private:
  int saved_ = -1;
};
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::string gigabytes(double bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f GB", bytes / 1e9);
  return buf;
}

void orient_toward_sensors(open3d::geometry::PointCloud& cloud, const std::vector<Eigen::Vector3f>& origins) {
  tbb::parallel_for(size_t{0}, cloud.points_.size(), [&](size_t i) {
    const Eigen::Vector3d to_sensor = origins[i].cast<double>() - cloud.points_[i];
    if (cloud.normals_[i].dot(to_sensor) < 0) cloud.normals_[i] = -cloud.normals_[i];
  });
}

// Keeps the faces whose every vertex passes `keep_vertex` and whose centroid
// passes `keep_face`; drops unreferenced vertices.
TriangleMesh filtered_mesh(const open3d::geometry::TriangleMesh& mesh, const std::vector<uint8_t>& keep_face) {
  TriangleMesh out;
  std::vector<int64_t> remap(mesh.vertices_.size(), -1);
  for (size_t f = 0; f < mesh.triangles_.size(); ++f) {
    if (!keep_face[f]) continue;
    std::array<uint32_t, 3> face{};
    for (int c = 0; c < 3; ++c) {
      const auto v = static_cast<size_t>(mesh.triangles_[f][c]);
      if (remap[v] < 0) {
        remap[v] = static_cast<int64_t>(out.vertices.size());
        const Eigen::Vector3d& p = mesh.vertices_[v];
        out.vertices.push_back({static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())});
      }
      face[static_cast<size_t>(c)] = static_cast<uint32_t>(remap[v]);
    }
    out.faces.push_back(face);
  }
  return out;
}
}  // namespace

double estimated_poisson_bytes(size_t points, int depth) {
  static const double per_point[] = {180, 180, 180, 180, 180, 180, 180, 180, 180, 450, 950, 1800, 3000, 4500};
  const double bytes = depth < 14 ? per_point[depth] : 4500 * std::pow(1.5, depth - 13);
  return 2e8 + bytes * static_cast<double>(points);
}

double available_memory_bytes() {
  std::ifstream meminfo("/proc/meminfo");
  std::string key;
  double kb = 0;
  while (meminfo >> key >> kb) {
    if (key == "MemAvailable:") return kb * 1024;
    meminfo.ignore(256, '\n');
  }
  return 8e9;
}

namespace {
double largest_extent(const std::vector<Eigen::Vector3f>& points) {
  if (points.empty()) return 0;
  Eigen::Vector3f lo = points.front(), hi = points.front();
  for (const auto& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return static_cast<double>((hi - lo).maxCoeff());
}
}  // namespace

int depth_for_cell(const std::vector<Eigen::Vector3f>& points, double cell) {
  if (!(cell > 0)) throw Error("the finest Poisson cell must be positive");
  const double cells = kPoissonScale * largest_extent(points) / cell;
  return std::clamp(static_cast<int>(std::ceil(std::log2(std::max(cells, 2.0)))), 1, 16);
}

double cell_of_depth(const std::vector<Eigen::Vector3f>& points, int depth) {
  return kPoissonScale * largest_extent(points) / std::ldexp(1.0, depth);
}

SurfaceResult reconstruct_surface(const std::vector<Eigen::Vector3f>& points, const std::vector<Eigen::Vector3f>& origins,
                                  const PoissonSettings& s, const std::string& what) {
  if (points.size() < 50)
    throw Error(what + ": only " + std::to_string(points.size()) + " points, too few for a surface (need 50)");
  SurfaceResult result;
  result.input_points = points.size();
  result.depth = s.finest_cell > 0 ? depth_for_cell(points, s.finest_cell) : s.depth;
  result.cell = cell_of_depth(points, result.depth);
  result.estimated_bytes = estimated_poisson_bytes(points.size(), result.depth);
  if (s.memory_cap_bytes > 0 && result.estimated_bytes > s.memory_cap_bytes)
    throw Error(what + ": Poisson at depth " + std::to_string(result.depth) + " on " + std::to_string(points.size()) +
                " points needs an estimated " + gigabytes(result.estimated_bytes) + ", above the memory cap of " +
                gigabytes(s.memory_cap_bytes) + "; lower the depth, thin more, shorten the window or raise --memory-cap-gb");
  open3d::utility::SetVerbosityLevel(open3d::utility::VerbosityLevel::Error);
  open3d::geometry::PointCloud cloud;
  cloud.points_.resize(points.size());
  for (size_t i = 0; i < points.size(); ++i) cloud.points_[i] = points[i].cast<double>();

  auto t = Clock::now();
  cloud.EstimateNormals(open3d::geometry::KDTreeSearchParamKNN(s.normal_k), /*fast_normal_computation=*/true);
  orient_toward_sensors(cloud, origins);
  result.seconds_normals = seconds_since(t);

  t = Clock::now();
  // Not a structured binding: clang 14 cannot capture one in the lambdas below.
  auto poisson = [&] {
    const QuietStdout quiet;
    return open3d::geometry::TriangleMesh::CreateFromPointCloudPoisson(cloud, static_cast<size_t>(result.depth), 0, kPoissonScale);
  }();
  auto& mesh = std::get<0>(poisson);
  auto& densities = std::get<1>(poisson);
  result.seconds_poisson = seconds_since(t);
  result.faces_untrimmed = mesh->triangles_.size();

  t = Clock::now();
  std::vector<uint8_t> keep(mesh->triangles_.size(), 1);
  if (s.trim == "density" || s.trim == "both") {
    std::vector<double> sorted = densities;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(s.density_quantile * (sorted.size() - 1)),
                     sorted.end());
    const double threshold = sorted[static_cast<size_t>(s.density_quantile * (sorted.size() - 1))];
    for (size_t f = 0; f < keep.size(); ++f)
      for (int c = 0; c < 3; ++c)
        if (densities[static_cast<size_t>(mesh->triangles_[f][c])] < threshold) keep[f] = 0;
  }
  if (s.trim == "distance" || s.trim == "both") {
    const PointIndex index(points);
    const float limit = static_cast<float>(s.trim_distance * s.trim_distance);
    tbb::parallel_for(size_t{0}, keep.size(), [&](size_t f) {
      if (!keep[f]) return;
      const Eigen::Vector3i& tri = mesh->triangles_[f];
      const Eigen::Vector3d centroid = (mesh->vertices_[static_cast<size_t>(tri[0])] + mesh->vertices_[static_cast<size_t>(tri[1])] +
                                        mesh->vertices_[static_cast<size_t>(tri[2])]) / 3.0;
      if (index.nearest_squared_distance(centroid.cast<float>()) > limit) keep[f] = 0;
    });
  }
  result.mesh = filtered_mesh(*mesh, keep);
  result.seconds_trim = seconds_since(t);
  return result;
}

}  // namespace wildocc
