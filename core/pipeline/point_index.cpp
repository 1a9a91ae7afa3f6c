#include "core/pipeline/point_index.h"

#include <nanoflann.hpp>

namespace wildocc {

namespace {
struct Adaptor {
  const std::vector<Eigen::Vector3f>& points;
  size_t kdtree_get_point_count() const { return points.size(); }
  float kdtree_get_pt(size_t i, size_t dim) const { return points[i][static_cast<Eigen::Index>(dim)]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const { return false; }
};
using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, Adaptor>, Adaptor, 3, uint32_t>;
}  // namespace

struct PointIndex::Impl {
  explicit Impl(const std::vector<Eigen::Vector3f>& points)
      : adaptor{points}, tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(12)) {
    tree.buildIndex();
  }
  Adaptor adaptor;
  Tree tree;
};

PointIndex::PointIndex(const std::vector<Eigen::Vector3f>& points) : impl_(std::make_unique<Impl>(points)) {}
PointIndex::~PointIndex() = default;
PointIndex::PointIndex(PointIndex&&) noexcept = default;

size_t PointIndex::knn(const Eigen::Vector3f& q, size_t k, uint32_t* indices, float* d2) const {
  return impl_->tree.knnSearch(q.data(), k, indices, d2);
}

float PointIndex::nearest_squared_distance(const Eigen::Vector3f& q) const {
  uint32_t index = 0;
  float d2 = std::numeric_limits<float>::infinity();
  impl_->tree.knnSearch(q.data(), 1, &index, &d2);
  return d2;
}

}  // namespace wildocc
