#include "core/pipeline/reconstruct.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>
#include <numeric>
#include <unordered_map>
#include <cstdio>

#include "core/common/error.h"
#include "core/pipeline/point_index.h"
#include "core/pipeline/poisson_process.h"

namespace wildocc {

namespace {
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::string gigabytes(double bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f GB", bytes / 1e9);
  return buf;
}

void orient_toward_sensors(OrientedPoints& cloud, const std::vector<Eigen::Vector3f>& origins) {
  tbb::parallel_for(size_t{0}, cloud.points.size(), [&](size_t i) {
    const Eigen::Vector3d to_sensor = origins[i].cast<double>() - cloud.points[i];
    if (cloud.normals[i].dot(to_sensor) < 0) cloud.normals[i] = -cloud.normals[i];
  });
}

// Keeps the faces whose every vertex passes `keep_vertex` and whose centroid
// passes `keep_face`; drops unreferenced vertices.
TriangleMesh filtered_mesh(const PoissonMesh& mesh, const std::vector<uint8_t>& keep_face) {
  TriangleMesh out;
  std::vector<int64_t> remap(mesh.vertices.size(), -1);
  for (size_t f = 0; f < mesh.triangles.size(); ++f) {
    if (!keep_face[f]) continue;
    std::array<uint32_t, 3> face{};
    for (int c = 0; c < 3; ++c) {
      const auto v = static_cast<size_t>(mesh.triangles[f][c]);
      if (remap[v] < 0) {
        remap[v] = static_cast<int64_t>(out.vertices.size());
        const Eigen::Vector3d& p = mesh.vertices[v];
        out.vertices.push_back({static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())});
      }
      face[static_cast<size_t>(c)] = static_cast<uint32_t>(remap[v]);
    }
    out.faces.push_back(face);
  }
  return out;
}

Eigen::Vector3d face_centroid(const PoissonMesh& mesh, size_t f) {
  const Eigen::Vector3i& tri = mesh.triangles[f];
  return (mesh.vertices[static_cast<size_t>(tri[0])] + mesh.vertices[static_cast<size_t>(tri[1])] +
          mesh.vertices[static_cast<size_t>(tri[2])]) / 3.0;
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

namespace {
// `given`: normals estimated before (range image), Zero where there is none;
// only those points get the k-NN plane fit.
OrientedPoints oriented_cloud(const std::vector<Eigen::Vector3f>& points, const std::vector<Eigen::Vector3f>& origins,
                                            int normal_k, const std::vector<Eigen::Vector3f>* given) {
  OrientedPoints cloud;
  cloud.points.resize(points.size());
  for (size_t i = 0; i < points.size(); ++i) cloud.points[i] = points[i].cast<double>();
  if (!given) {
    cloud.normals = plane_normals(points, static_cast<size_t>(normal_k));
  } else {
    if (given->size() != points.size()) throw Error("normals given for " + std::to_string(given->size()) + " of " + std::to_string(points.size()) + " points");
    std::vector<size_t> missing;
    for (size_t i = 0; i < points.size(); ++i)
      if ((*given)[i].squaredNorm() < 0.5f) missing.push_back(i);
    cloud.normals = missing.empty() ? std::vector<Eigen::Vector3d>(points.size())
                                     : plane_normals(points, static_cast<size_t>(normal_k), &missing);
    for (size_t i = 0; i < points.size(); ++i)
      if ((*given)[i].squaredNorm() >= 0.5f) cloud.normals[i] = (*given)[i].cast<double>();
  }
  orient_toward_sensors(cloud, origins);
  return cloud;
}


void check_enough_points(size_t count, const std::string& what) {
  if (count < kFewestSurfacePoints)
    throw Error(what + ": only " + std::to_string(count) + " points, too few for a surface (need " +
                std::to_string(kFewestSurfacePoints) + ")");
}

void check_memory(const SurfaceResult& r, const PoissonSettings& s, size_t points, const std::string& what) {
  if (s.memory_cap_bytes > 0 && r.estimated_bytes > s.memory_cap_bytes)
    throw Error(what + ": Poisson at depth " + std::to_string(r.depth) + " on " + std::to_string(points) + " points needs an estimated " +
                gigabytes(r.estimated_bytes) + ", above the memory cap of " + gigabytes(s.memory_cap_bytes) +
                "; lower the depth, thin more, shorten the window, tile it or raise --memory-cap-gb");
}

// Which faces survive the density quantile and the distance to the input points.
std::vector<uint8_t> faces_to_keep(const PoissonMesh& mesh, const std::vector<double>& densities,
                                   const std::vector<Eigen::Vector3f>& points, const PoissonSettings& s) {
  std::vector<uint8_t> keep(mesh.triangles.size(), 1);
  if ((s.trim == "density" || s.trim == "both") && !densities.empty()) {
    std::vector<double> sorted = densities;
    const auto nth = static_cast<size_t>(s.density_quantile * static_cast<double>(sorted.size() - 1));
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(nth), sorted.end());
    const double threshold = sorted[nth];
    for (size_t f = 0; f < keep.size(); ++f)
      for (int c = 0; c < 3; ++c)
        if (densities[static_cast<size_t>(mesh.triangles[f][c])] < threshold) keep[f] = 0;
  }
  // A distance of 0 is no distance trim (it would drop every face not centred on an input point).
  if ((s.trim == "distance" || s.trim == "both") && s.trim_distance > 0) {
    const PointIndex index(points);
    const float limit = static_cast<float>(s.trim_distance * s.trim_distance);
    tbb::parallel_for(size_t{0}, keep.size(), [&](size_t f) {
      if (keep[f] && index.nearest_squared_distance(face_centroid(mesh, f).cast<float>()) > limit) keep[f] = 0;
    });
  }
  return keep;
}

// Trimming of a solved mesh; faces outside `inside` dropped. `points` are the
// Poisson input in float, for the distance trim.
SurfaceResult trimmed(const PoissonSolve& solved, const std::vector<Eigen::Vector3f>& points, int depth, const PoissonSettings& s,
                      const std::function<bool(const Eigen::Vector3d&)>& inside) {
  SurfaceResult result;
  result.input_points = points.size();
  result.depth = depth;
  result.cell = cell_of_depth(points, depth);
  result.seconds_poisson = solved.seconds;
  const auto& mesh = solved.mesh;
  result.faces_untrimmed = mesh.triangles.size();
  const auto t = Clock::now();
  std::vector<uint8_t> keep = faces_to_keep(mesh, solved.densities, points, s);
  if (inside)
    for (size_t f = 0; f < keep.size(); ++f)
      if (keep[f] && !inside(face_centroid(mesh, f))) keep[f] = 0;
  result.mesh = filtered_mesh(mesh, keep);
  result.seconds_trim = seconds_since(t);
  return result;
}

int chosen_depth(const std::vector<Eigen::Vector3f>& points, const PoissonSettings& s) {
  return s.finest_cell > 0 ? depth_for_cell(points, s.finest_cell) : s.depth;
}

// One square XY tile: its own half-open core and the points within the margin around it.
struct Tile {
  double x0, y0, x1, y1;
  std::vector<size_t> members;
  bool in_core(const Eigen::Vector3d& p) const { return p.x() >= x0 && p.x() < x1 && p.y() >= y0 && p.y() < y1; }
};

std::vector<Tile> cut_into_tiles(const std::vector<Eigen::Vector3f>& points, double side, double margin) {
  Eigen::Vector2d lo(points.front().x(), points.front().y()), hi = lo;
  for (const auto& p : points) {
    lo = lo.cwiseMin(Eigen::Vector2d(p.x(), p.y()));
    hi = hi.cwiseMax(Eigen::Vector2d(p.x(), p.y()));
  }
  const auto count = [&](int axis) { return std::max(1, static_cast<int>(std::ceil((hi[axis] - lo[axis]) / side))); };
  const int nx = count(0), ny = count(1);
  std::vector<Tile> tiles;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      // The last row and column reach past the extent, so every point has a core.
      const double x0 = i == 0 ? -HUGE_VAL : lo.x() + side * i, x1 = i == nx - 1 ? HUGE_VAL : lo.x() + side * (i + 1);
      const double y0 = j == 0 ? -HUGE_VAL : lo.y() + side * j, y1 = j == ny - 1 ? HUGE_VAL : lo.y() + side * (j + 1);
      tiles.push_back({x0, y0, x1, y1, {}});
    }
  for (size_t n = 0; n < points.size(); ++n) {
    const double x = points[n].x(), y = points[n].y();
    const int i0 = std::clamp(static_cast<int>(std::floor((x - margin - lo.x()) / side)), 0, nx - 1);
    const int i1 = std::clamp(static_cast<int>(std::floor((x + margin - lo.x()) / side)), 0, nx - 1);
    const int j0 = std::clamp(static_cast<int>(std::floor((y - margin - lo.y()) / side)), 0, ny - 1);
    const int j1 = std::clamp(static_cast<int>(std::floor((y + margin - lo.y()) / side)), 0, ny - 1);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) tiles[static_cast<size_t>(j * nx + i)].members.push_back(n);
  }
  return tiles;
}

// The vertices on an edge that only one face uses.
std::vector<uint32_t> open_edge_vertices(const TriangleMesh& m) {
  std::vector<uint64_t> edges;
  edges.reserve(3 * m.faces.size());
  for (const auto& f : m.faces)
    for (size_t e = 0; e < 3; ++e) {
      const uint32_t a = f[e], b = f[(e + 1) % 3];
      if (a != b) edges.push_back((uint64_t{std::min(a, b)} << 32) | std::max(a, b));
    }
  std::sort(edges.begin(), edges.end());
  std::vector<uint32_t> open;
  for (size_t i = 0; i < edges.size();) {
    size_t j = i + 1;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    if (j == i + 1)
      open.insert(open.end(), {static_cast<uint32_t>(edges[i] >> 32), static_cast<uint32_t>(edges[i])});
    i = j;
  }
  std::sort(open.begin(), open.end());
  open.erase(std::unique(open.begin(), open.end()), open.end());
  return open;
}

// One tile's mesh in the assembled one: its vertices from `first`, its
// open-edge vertices (assembled numbering), its finest cell.
struct TilePart {
  uint32_t first = 0;
  std::vector<uint32_t> open;
  double cell = 0;
};

// The tiles' open-edge vertices hashed by cubes of side `side` (the largest
// reach), to find each one's nearest of another tile.
class OpenEdgeHash {
 public:
  OpenEdgeHash(const TriangleMesh& mesh, const std::vector<TilePart>& parts, double side)
      : mesh_(mesh), parts_(parts), side_(side) {
    for (uint32_t n = 0; n < parts.size(); ++n)
      for (uint32_t v : parts[n].open) cubes_[key(cube_of(at(v)))].emplace_back(v, n);
  }

  // The nearest open-edge vertex of another tile than `part` within
  // kSeamReach cells of the finer of the two tiles (ties: the lower index);
  // `v` itself when there is none.
  uint32_t nearest_across(uint32_t v, uint32_t part) const {
    const Eigen::Vector3d p = at(v);
    const Eigen::Vector3i c = cube_of(p);
    double best = HUGE_VAL;
    uint32_t nearest = v;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto found = cubes_.find(key(c + Eigen::Vector3i(dx, dy, dz)));
          if (found == cubes_.end()) continue;
          for (const auto& [w, m] : found->second) {
            const double d = (at(w) - p).norm();
            if (m == part || d > kSeamReach * std::min(parts_[part].cell, parts_[m].cell)) continue;
            if (d < best || (d == best && w < nearest)) best = d, nearest = w;
          }
        }
    return nearest;
  }

 private:
  Eigen::Vector3d at(uint32_t v) const {
    return Eigen::Vector3d(mesh_.vertices[v][0], mesh_.vertices[v][1], mesh_.vertices[v][2]);
  }
  Eigen::Vector3i cube_of(const Eigen::Vector3d& p) const { return (p / side_).array().floor().cast<int>(); }
  // 21 bits an axis: cubes 2^21 apart share a key, kilometres away at any reach used.
  static uint64_t key(const Eigen::Vector3i& c) {
    const auto bits = [](int x) { return static_cast<uint64_t>(static_cast<uint32_t>(x) & 0x1fffff); };
    return bits(c.x()) << 42 | bits(c.y()) << 21 | bits(c.z());
  }

  const TriangleMesh& mesh_;
  const std::vector<TilePart>& parts_;
  double side_;
  std::unordered_map<uint64_t, std::vector<std::pair<uint32_t, uint32_t>>> cubes_;  // (vertex, part)
};

// SurfaceResult::seam_links of the assembled `mesh`: each open-edge vertex
// linked to its nearest of another tile.
VertexLinks seam_links(const TriangleMesh& mesh, const std::vector<TilePart>& parts) {
  double largest = 0;
  for (const TilePart& p : parts) largest = std::max(largest, kSeamReach * p.cell);
  if (parts.size() < 2 || !(largest > 0)) return {};
  const OpenEdgeHash hash(mesh, parts, largest);
  VertexLinks links;
  for (uint32_t n = 0; n < parts.size(); ++n)
    for (uint32_t v : parts[n].open)
      if (const uint32_t w = hash.nearest_across(v, n); w != v) links.push_back({v, w});
  return links;
}

void append_mesh(TriangleMesh& into, const TriangleMesh& part) {
  const auto offset = static_cast<uint32_t>(into.vertices.size());
  into.vertices.insert(into.vertices.end(), part.vertices.begin(), part.vertices.end());
  for (const auto& f : part.faces) into.faces.push_back({f[0] + offset, f[1] + offset, f[2] + offset});
}
}  // namespace

// The normal of the plane through each point's k nearest neighbours (the
// smallest eigenvector of their covariance), unoriented. Ours, not Open3D's
// EstimateNormals: the same fit through nanoflann (MEASURED.md: 1.7x Open3D's
// KDTreeFlann on k-NN) took 6.7 s against 8.3 s for the 1.4 M points of a
// 200-scan window, k = 50, 2 cores, with the same accuracy against the truth
// (91.04 / 78.83 against 91.04 / 78.82).
std::vector<Eigen::Vector3d> plane_normals(const std::vector<Eigen::Vector3f>& points, size_t k,
                                           const std::vector<size_t>* only) {
  std::vector<Eigen::Vector3d> normals(points.size(), Eigen::Vector3d::UnitZ());
  const PointIndex index(points);
  const size_t count = only ? only->size() : points.size();
  tbb::parallel_for(tbb::blocked_range<size_t>(0, count, 1024), [&](const tbb::blocked_range<size_t>& range) {
    std::vector<uint32_t> idx(k);
    std::vector<float> d2(k);
    for (size_t n = range.begin(); n != range.end(); ++n) {
      const size_t i = only ? (*only)[n] : n;
      const size_t found = index.knn(points[i], k, idx.data(), d2.data());
      if (found < 3) continue;
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (size_t m = 0; m < found; ++m) mean += points[idx[m]].cast<double>();
      mean /= static_cast<double>(found);
      Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
      for (size_t m = 0; m < found; ++m) {
        const Eigen::Vector3d d = points[idx[m]].cast<double>() - mean;
        covariance += d * d.transpose();
      }
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
      solver.computeDirect(covariance);
      const Eigen::Vector3d normal = solver.eigenvectors().col(0);
      if (normal.allFinite() && normal.squaredNorm() > 0.5) normals[i] = normal.normalized();
    }
  });
  return normals;
}

SurfaceResult reconstruct_surface(const std::vector<Eigen::Vector3f>& points, const std::vector<Eigen::Vector3f>& origins,
                                  const PoissonSettings& s, const std::string& what,
                                  const std::vector<Eigen::Vector3f>* normals) {
  PoissonSettings whole = s;
  whole.tile = 0;
  return reconstruct_tiled(points, origins, whole, what, normals);
}

SurfaceResult reconstruct_tiled(const std::vector<Eigen::Vector3f>& points, const std::vector<Eigen::Vector3f>& origins,
                                const PoissonSettings& s, const std::string& what,
                                const std::vector<Eigen::Vector3f>* normals) {
  return std::move(reconstruct_surfaces({SurfaceJob{points, origins, s, what, normals}}, 1).front());
}

namespace {
// One job's reconstructions before the solve: its tiles (one covering
// everything when untiled), each tile's points and depth, and the oriented
// cloud of every tile that holds enough points for a surface.
struct PreparedJob {
  std::vector<Tile> tiles;
  std::vector<std::vector<Eigen::Vector3f>> tile_points;
  std::vector<int> tile_depth;
  std::vector<OrientedPoints> tile_cloud;
  std::vector<double> tile_bytes, tile_cell;
  double seconds_normals = 0;
  bool tiled = false;  // more than one tile
};

PreparedJob prepare(const SurfaceJob& job) {
  const PoissonSettings& s = job.settings;
  check_enough_points(job.points.size(), job.what);
  PreparedJob p;
  if (s.tile > 0) {
    if (!(s.tile_margin >= 0)) throw Error(job.what + ": the tile margin must not be negative");
    p.tiles = cut_into_tiles(job.points, s.tile, s.tile_margin);
  } else {
    p.tiles.push_back({-HUGE_VAL, -HUGE_VAL, HUGE_VAL, HUGE_VAL, {}});
  }
  const bool whole = s.tile <= 0;
  p.tiled = p.tiles.size() > 1;
  p.tile_points.resize(p.tiles.size());
  p.tile_depth.assign(p.tiles.size(), 0);
  p.tile_bytes.assign(p.tiles.size(), 0);
  p.tile_cell.assign(p.tiles.size(), 0);
  for (size_t n = 0; n < p.tiles.size(); ++n) {
    if (!whole)
      for (size_t i : p.tiles[n].members) p.tile_points[n].push_back(job.points[i]);
    const std::vector<Eigen::Vector3f>& points = whole ? job.points : p.tile_points[n];
    if (points.size() < kFewestSurfacePoints) continue;
    SurfaceResult estimate;
    estimate.depth = p.tile_depth[n] = chosen_depth(points, s);
    estimate.estimated_bytes = p.tile_bytes[n] = estimated_poisson_bytes(points.size(), estimate.depth);
    p.tile_cell[n] = cell_of_depth(points, estimate.depth);
    check_memory(estimate, s, points.size(), whole ? job.what : job.what + " (a tile)");
  }
  const auto t = Clock::now();
  OrientedPoints all = oriented_cloud(job.points, job.origins, s.normal_k, job.normals);
  p.seconds_normals = seconds_since(t);
  p.tile_cloud.resize(p.tiles.size());
  if (whole) {
    p.tile_cloud.front() = std::move(all);
    return p;
  }
  for (size_t n = 0; n < p.tiles.size(); ++n) {
    if (p.tile_points[n].size() < kFewestSurfacePoints) continue;
    for (size_t i : p.tiles[n].members) {
      p.tile_cloud[n].points.push_back(all.points[i]);
      p.tile_cloud[n].normals.push_back(all.normals[i]);
    }
  }
  return p;
}

// The job's mesh from its tiles' solves, in tile order (so the same whatever
// ran where).
SurfaceResult assemble(const SurfaceJob& job, const PreparedJob& p, std::vector<PoissonSolve>& solves, size_t& next_solve) {
  if (!p.tiled) {
    SurfaceResult r = trimmed(solves[next_solve++], job.points, p.tile_depth.front(), job.settings, {});
    r.seconds_normals = p.seconds_normals;
    r.estimated_bytes = p.tile_bytes.front();
    return r;
  }
  SurfaceResult result;
  result.input_points = job.points.size();
  result.seconds_normals = p.seconds_normals;
  result.tiles = 0;
  std::vector<TilePart> parts;
  for (size_t n = 0; n < p.tiles.size(); ++n) {
    const Tile& tile = p.tiles[n];
    if (p.tile_points[n].size() < kFewestSurfacePoints) {
      for (size_t i : tile.members)
        if (tile.in_core(job.points[i].cast<double>())) ++result.points_in_empty_tiles;
      continue;
    }
    const SurfaceResult part = trimmed(solves[next_solve++], p.tile_points[n], p.tile_depth[n], job.settings,
                                       [&tile](const Eigen::Vector3d& q) { return tile.in_core(q); });
    ++result.tiles;
    TilePart placed{static_cast<uint32_t>(result.mesh.vertices.size()), open_edge_vertices(part.mesh),
                    part.cell};
    for (uint32_t& v : placed.open) v += placed.first;
    parts.push_back(std::move(placed));
    append_mesh(result.mesh, part.mesh);
    result.faces_untrimmed += part.faces_untrimmed;
    if (part.depth > result.depth) {
      result.depth = part.depth;
      result.cell = part.cell;
    }
    result.seconds_poisson += part.seconds_poisson;
    result.seconds_trim += part.seconds_trim;
    result.estimated_bytes = std::max(result.estimated_bytes, p.tile_bytes[n]);
  }
  result.seam_links = seam_links(result.mesh, parts);
  return result;
}

// The largest sum of `processes` of the estimates: what that many solves at
// once may need.
double peak_of_concurrent(std::vector<double> bytes, int processes) {
  std::sort(bytes.rbegin(), bytes.rend());
  bytes.resize(std::min(bytes.size(), static_cast<size_t>(std::max(processes, 1))));
  return std::accumulate(bytes.begin(), bytes.end(), 0.0);
}
}  // namespace

std::vector<SurfaceResult> reconstruct_surfaces(const std::vector<SurfaceJob>& jobs, int processes) {
  std::vector<PreparedJob> prepared;
  prepared.reserve(jobs.size());
  for (const SurfaceJob& job : jobs) prepared.push_back(prepare(job));
  std::vector<PoissonTask> tasks;
  std::vector<double> bytes;
  double cap = 0;
  for (size_t j = 0; j < jobs.size(); ++j) {
    const double job_cap = jobs[j].settings.memory_cap_bytes;
    if (job_cap > 0) cap = cap > 0 ? std::min(cap, job_cap) : job_cap;
    for (size_t n = 0; n < prepared[j].tiles.size(); ++n) {
      if (prepared[j].tile_depth[n] == 0) continue;  // too few points
      const auto& cloud = prepared[j].tile_cloud[n];
      const std::string what = prepared[j].tiled ? jobs[j].what + " (tile " + std::to_string(n + 1) + ")" : jobs[j].what;
      // Poisson's time follows the octree's finest nodes: ~ the surface's
      // area (the points, thinned to a spacing) over the cell squared.
      const double cell = std::max(prepared[j].tile_cell[n], 1e-6);
      const double cost = static_cast<double>(cloud.points.size()) / (cell * cell);
      tasks.push_back({&cloud, prepared[j].tile_depth[n], what, cost});
      bytes.push_back(prepared[j].tile_bytes[n]);
    }
  }
  // Solves at once within the memory cap: one at a time when even two would pass it.
  if (cap > 0 && peak_of_concurrent(bytes, processes) > cap) processes = 1;
  std::vector<PoissonSolve> solves = solve_poisson_all(tasks, processes);
  std::vector<SurfaceResult> results;
  size_t next_solve = 0;
  for (size_t j = 0; j < jobs.size(); ++j) results.push_back(assemble(jobs[j], prepared[j], solves, next_solve));
  return results;
}

}  // namespace wildocc
