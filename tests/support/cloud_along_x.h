#pragma once
// A window's aggregated cloud for the vote's and aggregation's tests:
// labelled points at (x, 0.1, 0.1), all non-ground, all seen from one scan at
// the origin.
#include <initializer_list>
#include <utility>

#include "core/pipeline/aggregate.h"

namespace wildocc::test {

inline AggregatedCloud cloud_along_x(std::initializer_list<std::pair<float, uint16_t>> points) {
  AggregatedCloud cloud;
  cloud.first_scan = 0;
  cloud.last_scan = 1;
  cloud.sensor_origin_of_scan = {Eigen::Vector3f::Zero()};
  for (const auto& [x, raw] : points) {
    cloud.points.emplace_back(x, 0.1f, 0.1f);
    cloud.labels.push_back(raw);
    cloud.scan.push_back(0);
    cloud.ground.push_back(0);
  }
  return cloud;
}

}  // namespace wildocc::test
