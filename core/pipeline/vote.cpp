#include "core/pipeline/vote.h"

#include <tbb/parallel_for.h>

#include <array>
#include <cmath>

#include "core/common/error.h"
#include "core/ontology/ontology.h"
#include "core/pipeline/aggregate.h"

namespace wildocc {

LabelledPoints::LabelledPoints(const AggregatedCloud& cloud, const Ontology& ontology) {
  for (size_t i = 0; i < cloud.size(); ++i) {
    const uint8_t cls = ontology.to_occupancy(cloud.labels[i]);
    if (cls == kIgnore || cls == kEmpty) continue;
    points_.push_back(cloud.points[i]);
    classes_.push_back(cls);
  }
  if (points_.empty()) throw Error("the window has no labelled points to vote with");
  index_ = std::make_unique<PointIndex>(points_);
}

VoteResult vote_labels(const LabelledPoints& labelled, const std::vector<uint8_t>& occupied,
                       const Eigen::Isometry3d& world_from_ego, const GridSpec& g, VoteMode mode, int k_in) {
  VoteResult r;
  for (size_t v = 0; v < occupied.size(); ++v)
    if (occupied[v]) r.voxels.push_back(static_cast<uint32_t>(v));
  const size_t n = r.voxels.size();
  r.labels.resize(n);
  r.confidence.resize(n);
  r.nearest_distance.resize(n);
  const size_t k = mode == VoteMode::Nearest ? 1 : static_cast<size_t>(std::max(1, k_in));
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n), [&](const tbb::blocked_range<size_t>& range) {
    std::vector<uint32_t> idx(k);
    std::vector<float> d2(k);
    for (size_t q = range.begin(); q != range.end(); ++q) {
      const auto [i, j, kk] = g.unravel(r.voxels[q]);
      const Eigen::Vector3f centre = (world_from_ego * g.center(i, j, kk)).cast<float>();
      const size_t found = labelled.index().knn(centre, k, idx.data(), d2.data());
      std::array<uint16_t, 256> votes{};
      uint16_t best = 0;
      for (size_t m = 0; m < found; ++m) best = std::max<uint16_t>(best, ++votes[labelled.classes()[idx[m]]]);
      // Ties: the tied class whose member is nearest (neighbours come sorted).
      uint8_t winner = labelled.classes()[idx[0]];
      for (size_t m = 0; m < found; ++m)
        if (votes[labelled.classes()[idx[m]]] == best) {
          winner = labelled.classes()[idx[m]];
          break;
        }
      r.labels[q] = winner;
      r.confidence[q] = static_cast<float>(best) / static_cast<float>(k);
      r.nearest_distance[q] = std::sqrt(d2[0]);
    }
  });
  return r;
}

}  // namespace wildocc
