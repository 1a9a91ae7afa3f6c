#include "core/grid/grid_spec.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <sstream>

#include "core/common/error.h"
#include "core/common/rigid.h"

namespace wildocc {

Eigen::Isometry3d GridSpec::default_sensor_to_ego() {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return t;
}

void check_grid_dims(const VoxelIndex& dims) {
  size_t voxels = 1;
  for (int extent : dims) {
    if (extent <= 0) throw Error("grid: dimensions must be positive");
    voxels *= static_cast<size_t>(extent);
    if (voxels > kMaxGridVoxels)
      throw Error("grid: " + std::to_string(dims[0]) + "×" + std::to_string(dims[1]) + "×" + std::to_string(dims[2]) +
                  " voxels is more than the 2^30 a grid may hold (is the voxel size right?)");
  }
}

GridSpec GridSpec::from_range(const std::array<double, 6>& range, double voxel_size) {
  if (!(voxel_size > 0) || !std::isfinite(voxel_size)) throw Error("grid: voxel size must be a positive number");
  for (double bound : range)
    if (!std::isfinite(bound)) throw Error("grid: the range must be six finite numbers");
  GridSpec spec;
  spec.voxel_size = voxel_size;
  spec.min = Eigen::Vector3d(range[0], range[1], range[2]);
  for (int a = 0; a < 3; ++a) {
    const double extent = range[static_cast<size_t>(a + 3)] - range[static_cast<size_t>(a)];
    const double cells = extent / voxel_size;
    if (!(cells < static_cast<double>(kMaxGridVoxels) + 1))
      throw Error("grid: " + std::to_string(extent) + " m along axis " + std::to_string(a) + " is more than 2^30 voxels of " +
                  std::to_string(voxel_size) + " m");
    const long rounded = std::lround(cells);
    if (rounded <= 0 || std::abs(cells - static_cast<double>(rounded)) > 1e-6)
      throw Error("grid: extent " + std::to_string(extent) + " m along axis " + std::to_string(a) +
                  " is not a positive whole number of " + std::to_string(voxel_size) + " m voxels");
    spec.dims[static_cast<size_t>(a)] = static_cast<int>(rounded);
  }
  check_grid_dims(spec.dims);
  return spec;
}

bool GridSpec::is_preset(const std::string& name) {
  return name == "paper" || name == "wildocc-v1" || name == "wildocc-v2";
}

GridSpec GridSpec::preset(const std::string& name) {
  if (name == "paper") return paper_default();
  if (name == "wildocc-v1") {
    GridSpec spec = from_range({-20, -10, -2, 0, 10, 6}, 0.2);
    spec.sensor_to_ego = Eigen::Isometry3d::Identity();
    return spec;
  }
  if (name == "wildocc-v2") return from_range({0, -16, -2, 32, 16, 6}, 0.2);
  throw Error("unknown grid '" + name + "' (paper, wildocc-v1, wildocc-v2, or a grid YAML file)");
}

GridSpec GridSpec::from_name_or_file(const std::string& name_or_file) {
  if (is_preset(name_or_file)) return preset(name_or_file);
  if (!std::filesystem::exists(name_or_file))
    throw Error("--grid " + name_or_file + ": neither a preset (paper, wildocc-v1, wildocc-v2) nor an existing YAML file");
  return from_yaml_file(name_or_file);
}

VoxelIndex GridSpec::unravel(size_t linear) const {
  const int k = static_cast<int>(linear % static_cast<size_t>(dims[2]));
  linear /= static_cast<size_t>(dims[2]);
  const int j = static_cast<int>(linear % static_cast<size_t>(dims[1]));
  return {static_cast<int>(linear / static_cast<size_t>(dims[1])), j, k};
}

std::optional<VoxelIndex> GridSpec::voxel_of(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d q = (p - min) / voxel_size;
  VoxelIndex v{};
  for (int a = 0; a < 3; ++a) {
    // Compared as doubles first: a far point (1e20 m) or NaN never reaches the int cast.
    const double cell = std::floor(q[a]);
    if (!(cell >= 0 && cell < dims[static_cast<size_t>(a)])) return std::nullopt;
    v[static_cast<size_t>(a)] = static_cast<int>(cell);
  }
  return v;
}

bool GridSpec::same_geometry(const GridSpec& o, double tol) const {
  return dims == o.dims && std::abs(voxel_size - o.voxel_size) < tol && (min - o.min).norm() < tol &&
         (sensor_to_ego.matrix() - o.sensor_to_ego.matrix()).norm() < tol;
}

std::string GridSpec::describe() const {
  std::ostringstream out;
  const Eigen::Vector3d mx = max();
  out << dims[0] << "×" << dims[1] << "×" << dims[2] << " voxels of " << voxel_size << " m over x[" << min.x() << ", "
      << mx.x() << "] y[" << min.y() << ", " << mx.y() << "] z[" << min.z() << ", " << mx.z() << "]";
  return out.str();
}

GridSpec GridSpec::from_yaml_file(const std::filesystem::path& file) {
  try {
    YAML::Node root = YAML::LoadFile(file.string());
    YAML::Node grid = root["grid"] ? root["grid"] : root;
    if (!grid["range"] || grid["range"].size() != 6) throw DataError(file, "grid: 'range' needs 6 numbers");
    if (!grid["voxel_size"]) throw DataError(file, "grid: 'voxel_size' is missing");
    std::array<double, 6> range{};
    for (size_t i = 0; i < 6; ++i) range[i] = grid["range"][i].as<double>();
    GridSpec spec;
    try {
      spec = from_range(range, grid["voxel_size"].as<double>());
    } catch (const DataError&) {
      throw;
    } catch (const Error& e) {
      throw DataError(file, e.what());
    }
    if (YAML::Node m = grid["sensor_to_ego"]) {
      if (m.size() != 12) throw DataError(file, "grid: 'sensor_to_ego' needs 12 numbers (row-major 3×4)");
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 4; ++c) spec.sensor_to_ego.matrix()(r, c) = m[static_cast<size_t>(r * 4 + c)].as<double>();
      if (const auto problem = rotation_problem(spec.sensor_to_ego.linear()))
        throw DataError(file, "grid: 'sensor_to_ego' rotation is " + *problem);
      if (!spec.sensor_to_ego.translation().allFinite())
        throw DataError(file, "grid: 'sensor_to_ego' translation is not finite");
    }
    return spec;
  } catch (const YAML::Exception& e) {
    throw DataError(file, std::string("invalid grid YAML: ") + e.what());
  }
}

std::string GridSpec::to_yaml() const {
  std::ostringstream out;
  out.precision(12);
  const Eigen::Vector3d mx = max();
  out << "grid:\n  range: [" << min.x() << ", " << min.y() << ", " << min.z() << ", " << mx.x() << ", " << mx.y()
      << ", " << mx.z() << "]\n  voxel_size: " << voxel_size << "\n  sensor_to_ego: [";
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) out << ((r || c) ? ", " : "") << sensor_to_ego.matrix()(r, c);
  out << "]\n";
  return out.str();
}

}  // namespace wildocc
