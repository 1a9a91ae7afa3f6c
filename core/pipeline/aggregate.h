#pragma once
// Stage 1–2: multi-frame aggregation of a window of scans in the world frame
// (dynamic classes and the robot itself left out, cropped to the window's
// grids, duplicates thinned) and the ground / non-ground split.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/pipeline/gt_config.h"

namespace wildocc {

class Sequence;
class Progress;

struct AggregatedCloud {
  std::vector<Eigen::Vector3f> points;  // world frame
  std::vector<uint16_t> labels;         // raw ids
  std::vector<float> intensity;         // as read from the scan
  std::vector<uint32_t> scan;           // index of the scan each point was seen from
  std::vector<uint32_t> point_in_scan;  // its index among that scan's returns (Scan::points)
  std::vector<uint8_t> ground;          // 1: ground class
  std::vector<Eigen::Vector3f> sensor_origin_of_scan;  // indexed by scan − first_scan
  size_t first_scan = 0, last_scan = 0;                // [first, last)
  size_t raw_points = 0;                               // before crop and thinning
  size_t unlabelled_points = 0;  // in the crop, of a class mapped to ignore (void, sky); dropped or not

  size_t size() const { return points.size(); }
  Eigen::Vector3f sensor_origin(size_t point) const { return sensor_origin_of_scan[scan[point] - first_scan]; }
};

// A key for the cell of side `size` holding p (21 bits a coordinate, so
// unique within ±125 km at 0.12 m); bit 63 is left free.
uint64_t thinning_cell(const Eigen::Vector3f& p, double size);

// World-frame box holding every grid of the window, grown by `margin`.
std::pair<Eigen::Vector3d, Eigen::Vector3d> window_bounds(const Sequence& seq, size_t first, size_t last,
                                                          const GridSpec& grid, double margin);

// Throws DataError for an empty window or when no point falls in its grids.
AggregatedCloud aggregate_window(const Sequence& seq, size_t first, size_t last, const GtConfig& config,
                                 Progress& progress);

}  // namespace wildocc
