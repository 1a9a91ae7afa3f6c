#pragma once
// A procedural off-road scene: a height-field terrain with material regions
// (grass, dirt, mud, puddles of flat water in hollows), a trail, and objects
// (trees, bushes, barriers, rubble, poles, fences). All in the world (map)
// frame, metres, z up. Everything the LiDAR, the camera and the truth see
// comes from this one description.
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "core/ontology/ontology.h"

namespace wildocc::synth {

// RELLIS-3D raw ids the scene uses (resources/ontology/rellis3d.yaml).
namespace raw {
inline constexpr uint16_t kDirt = 1, kGrass = 3, kTree = 4, kPole = 5, kFence = 18, kBush = 19, kBarrier = 27,
                          kPuddle = 31, kMud = 33, kRubble = 34;
}

struct SceneConfig {
  uint64_t seed = 1;
  double trail_length = 80;     // metres of trail along +x (synth derives it from the scan count)
  double margin = 40;           // terrain beyond the trail's ends and sides
  double trail_width = 3.0;
  double hill_amplitude = 1.2;  // metres, long-wavelength relief
  double trees_per_100m2 = 0.45;
  double bushes_per_100m2 = 1.2;
  double rubble_per_100m2 = 0.25;
  double puddles_per_100m = 2.5;
  double barrier_spacing = 25;  // metres between barriers along the trail
  int poles = 6;
  int fences = 3;
  // The paper's Fig. 2 case: a bush 0.2–0.6 m from a barrier or a tree trunk,
  // this many pairs per 100 m of trail (placed first; 0 leaves a world as it was).
  double close_pairs_per_100m = 0;
};

enum class Shape { Box, Cylinder, Ellipsoid };

struct SceneObject {
  uint16_t raw_class = 0;
  Shape shape = Shape::Box;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  // Box: half extents; Cylinder: (radius, radius, half height); Ellipsoid: radii.
  Eigen::Vector3d half = Eigen::Vector3d::Ones();
  double yaw = 0;
  // Foliage lets beams through: hits are drawn with this extinction per metre
  // inside the volume. 0 = solid surface.
  double extinction = 0;
  Rgb albedo{128, 128, 128};
  Eigen::Matrix3d world_from_local = Eigen::Matrix3d::Identity();
  double bound_radius = 1;
};

// Terrain: bilinear interpolation of a height raster (water surface included)
// and a material raster, both with `cell` spacing from `origin`.
class Terrain {
 public:
  Terrain() = default;
  Terrain(Eigen::Vector2d origin, double cell, int nx, int ny);
  double height(double x, double y) const;
  Eigen::Vector2d gradient(double x, double y) const;  // dH/dx, dH/dy of the interpolant
  Eigen::Vector3d normal(double x, double y) const;
  uint16_t material(double x, double y) const;
  bool covers(double x, double y) const;
  double lipschitz() const { return lipschitz_; }  // bound on |∇H|
  Eigen::Vector2d min() const { return origin_; }
  Eigen::Vector2d max() const { return origin_ + cell_ * Eigen::Vector2d(nx_ - 1, ny_ - 1); }

  // Builders (scene generation only).
  float& node_height(int ix, int iy) { return heights_[static_cast<size_t>(iy) * nx_ + ix]; }
  uint16_t& node_material(int ix, int iy) { return materials_[static_cast<size_t>(iy) * nx_ + ix]; }
  Eigen::Vector2d node_position(int ix, int iy) const { return origin_ + cell_ * Eigen::Vector2d(ix, iy); }
  int nx() const { return nx_; }
  int ny() const { return ny_; }
  void finish();  // computes the Lipschitz bound

 private:
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
  double cell_ = 0.1;
  int nx_ = 0, ny_ = 0;
  std::vector<float> heights_;
  std::vector<uint16_t> materials_;
  double lipschitz_ = 1;
};

struct Hit {
  double t = 0;
  uint16_t raw_class = 0;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  int object = -1;  // -1: terrain
  Rgb albedo{128, 128, 128};
};

class Rng;

class Scene {
 public:
  static Scene generate(const SceneConfig& config);

  const SceneConfig& config() const { return config_; }
  const Terrain& terrain() const { return terrain_; }
  const std::vector<SceneObject>& objects() const { return objects_; }
  // Trail centreline y(x) and its slope.
  double trail_y(double x) const;
  double trail_slope(double x) const;
  double distance_to_trail(double x, double y) const;
  // Raw class ids present in the scene, for random label noise.
  const std::vector<uint16_t>& classes() const { return classes_; }

  // Objects whose bounding sphere lies within `radius` of `point` (xy only).
  std::vector<int> objects_near(const Eigen::Vector2d& point, double radius) const;

  // First surface along the ray within t_max. Foliage stops the ray at a
  // random depth drawn from `rng`; without rng it acts as a solid surface.
  // `candidates` restricts the objects tested (nullptr: all).
  std::optional<Hit> intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double t_max,
                               const std::vector<int>* candidates, Rng* rng) const;
  std::optional<double> intersect_terrain(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                                          double t_max) const;
  // Class of the matter at a point: an object containing it (or within
  // `tolerance` of a solid), else the terrain material within `tolerance` of
  // the surface, else nothing.
  std::optional<uint16_t> class_at(const Eigen::Vector3d& p, double tolerance) const;

 private:
  void build_object_index();
  SceneConfig config_;
  Terrain terrain_;
  std::vector<SceneObject> objects_;
  std::vector<uint16_t> classes_;
  std::array<double, 4> trail_a_{}, trail_w_{}, trail_p_{};
  // Uniform 2D buckets of object ids for point queries.
  Eigen::Vector2d bucket_origin_ = Eigen::Vector2d::Zero();
  double bucket_size_ = 4;
  int bucket_nx_ = 0, bucket_ny_ = 0;
  std::vector<std::vector<int>> buckets_;
  friend class SceneBuilder;
};

// Ray–primitive tests in world coordinates; return entry and exit distances.
std::optional<std::pair<double, double>> intersect_object(const SceneObject& object, const Eigen::Vector3d& origin,
                                                          const Eigen::Vector3d& dir, Eigen::Vector3d* entry_normal);
bool object_contains(const SceneObject& object, const Eigen::Vector3d& p, double tolerance);

}  // namespace wildocc::synth
