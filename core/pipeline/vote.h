#pragma once
// Stage 6: each occupied voxel takes the majority class of its k nearest
// labelled points (ties: the tied class with the nearest point), or the class
// of the single nearest point (SurroundOcc). Keeps the vote confidence
// (winning votes / k) and the distance to the nearest point for review.
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "core/grid/grid_spec.h"
#include "core/pipeline/gt_config.h"
#include "core/pipeline/point_index.h"

namespace wildocc {

struct AggregatedCloud;
class Ontology;

// The labelled points of a window, indexed. Points of an ignored class are
// left out, or with `vote_ignore` kept as voters of class 255 (kIgnore), so a
// voxel whose vote they win is written ignore (GtConfig::unlabelled_points).
class LabelledPoints {
 public:
  LabelledPoints(const AggregatedCloud& cloud, const Ontology& ontology, bool vote_ignore = false);
  size_t size() const { return points_.size(); }
  const std::vector<Eigen::Vector3f>& points() const { return points_; }
  const std::vector<uint8_t>& classes() const { return classes_; }
  const PointIndex& index() const { return *index_; }

 private:
  std::vector<Eigen::Vector3f> points_;
  std::vector<uint8_t> classes_;  // occupancy ids
  std::unique_ptr<PointIndex> index_;
};

// VoteMode::InVoxel votes among the points inside the voxel when at least this many are.
inline constexpr size_t kInVoxelMinimum = 3;

struct VoteResult {
  std::vector<uint32_t> voxels;  // linear indices, ascending (C order)
  std::vector<uint8_t> labels;
  std::vector<float> confidence;
  std::vector<float> nearest_distance;
};

VoteResult vote_labels(const LabelledPoints& labelled, const std::vector<uint8_t>& occupied,
                       const Eigen::Isometry3d& world_from_ego, const GridSpec& grid, VoteMode mode, int k);

}  // namespace wildocc
