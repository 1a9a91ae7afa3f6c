#include "core/pipeline/vote.h"

#include <tbb/parallel_for.h>

#include <array>
#include <cmath>

#include "core/common/error.h"
#include "core/ontology/ontology.h"
#include "core/pipeline/aggregate.h"

namespace wildocc {

LabelledPoints::LabelledPoints(const AggregatedCloud& cloud, const Ontology& ontology, bool vote_ignore) {
  for (size_t i = 0; i < cloud.size(); ++i) {
    const uint8_t cls = ontology.to_occupancy(cloud.labels[i]);
    if ((cls == kIgnore && !vote_ignore) || cls == kEmpty) continue;
    points_.push_back(cloud.points[i]);
    classes_.push_back(cls);
  }
  if (points_.empty()) throw Error("the window has no labelled points to vote with");
  index_ = std::make_unique<PointIndex>(points_);
}

namespace {
// The neighbours (in their order, nearest first) that lie inside the voxel
// centred at `centre` (ego frame); returns how many.
size_t neighbours_inside(const LabelledPoints& labelled, const Eigen::Isometry3d& ego_from_world, const Eigen::Vector3d& centre,
                         double voxel_size, const uint32_t* idx, size_t found, uint32_t* inside) {
  size_t count = 0;
  for (size_t m = 0; m < found; ++m) {
    const Eigen::Vector3d offset = ego_from_world * labelled.points()[idx[m]].cast<double>() - centre;
    if ((offset.array().abs() <= 0.5 * voxel_size).all()) inside[count++] = idx[m];
  }
  return count;
}
}  // namespace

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
    std::vector<uint32_t> idx(k), inside(k);
    std::vector<float> d2(k);
    const Eigen::Isometry3d ego_from_world = world_from_ego.inverse();
    for (size_t q = range.begin(); q != range.end(); ++q) {
      const auto [i, j, kk] = g.unravel(r.voxels[q]);
      const Eigen::Vector3d centre_ego = g.center(i, j, kk);
      const Eigen::Vector3f centre = (world_from_ego * centre_ego).cast<float>();
      const size_t found = labelled.index().knn(centre, k, idx.data(), d2.data());
      const uint32_t* voters = idx.data();
      size_t count = found;
      if (mode == VoteMode::InVoxel) {
        const size_t n_inside = neighbours_inside(labelled, ego_from_world, centre_ego, g.voxel_size, idx.data(), found, inside.data());
        if (n_inside >= kInVoxelMinimum) voters = inside.data(), count = n_inside;
      }
      std::array<uint16_t, 256> votes{};
      uint16_t best = 0;
      for (size_t m = 0; m < count; ++m) best = std::max<uint16_t>(best, ++votes[labelled.classes()[voters[m]]]);
      // Ties: the tied class whose member is nearest (neighbours come sorted).
      uint8_t winner = labelled.classes()[voters[0]];
      for (size_t m = 0; m < count; ++m)
        if (votes[labelled.classes()[voters[m]]] == best) {
          winner = labelled.classes()[voters[m]];
          break;
        }
      r.labels[q] = winner;
      r.confidence[q] = static_cast<float>(best) / static_cast<float>(mode == VoteMode::InVoxel ? count : k);
      r.nearest_distance[q] = std::sqrt(d2[0]);
    }
  });
  return r;
}

}  // namespace wildocc
