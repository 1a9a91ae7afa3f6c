#pragma once
// k-nearest-neighbour search over a fixed point set (nanoflann kd-tree; its
// header stays in the .cpp).
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

namespace wildocc {

class PointIndex {
 public:
  // Keeps a reference to `points`: they must outlive the index.
  explicit PointIndex(const std::vector<Eigen::Vector3f>& points);
  ~PointIndex();
  PointIndex(PointIndex&&) noexcept;
  // Fills up to k neighbours, nearest first; returns how many.
  size_t knn(const Eigen::Vector3f& query, size_t k, uint32_t* indices, float* squared_distances) const;
  float nearest_squared_distance(const Eigen::Vector3f& query) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace wildocc
