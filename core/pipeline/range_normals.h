#pragma once
// Normals from a scan's organized range image: a scan's records form a
// beams × columns image (docs/conventions.md), so a point's surface
// neighbours are the returns beside it in beam and column — found by index,
// with no spatial search. Stage 3's alternative to the k-NN plane fit over
// the aggregated window (GtConfig::normals).
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/rellis/scan.h"

namespace wildocc {

// Beams of the organized scan (the OS1-64 of RELLIS-3D and the synthetic
// world); 0 when the record count is not a multiple of it.
int organized_beams(uint32_t record_count);

// For each listed point of `scan` (indices into scan.points), the normal of
// the plane through its range-image neighbourhood (beam ± 1, a few columns
// either side, so both directions span a similar distance), oriented toward
// the sensor (the scan's origin), in the sensor frame. Neighbours across a
// depth jump are left out; Zero where fewer than 5 neighbours from two beams
// remain or they do not lie on a clear plane (edges, foliage), so the caller
// falls back to the k-NN fit there.
std::vector<Eigen::Vector3f> range_image_normals(const Scan& scan, const std::vector<uint32_t>& points);

class Sequence;
struct AggregatedCloud;

// The range-image normal of every point of an aggregated window, in the
// world frame: each scan is read again (in parallel) and its kept points'
// normals rotated by its pose. Zero where range_image_normals has none.
std::vector<Eigen::Vector3f> window_range_normals(const Sequence& seq, const AggregatedCloud& cloud);

}  // namespace wildocc
