#include "core/grid/observed_voxels.h"

#include "core/common/error.h"

namespace wildocc {

namespace {
constexpr const char* kLidar = "mask_lidar";
constexpr const char* kCamera = "mask_camera";
constexpr uint8_t kEmptyLabel = 0;  // the occupancy id of empty (ontology.h's kEmpty)
}  // namespace

std::optional<std::vector<uint8_t>> observed_voxels(const OccupancyGrid& masks) {
  const std::vector<uint8_t>* lidar = masks.mask(kLidar);
  const std::vector<uint8_t>* camera = masks.mask(kCamera);
  if (!lidar && !camera) return std::nullopt;
  std::vector<uint8_t> observed(masks.size(), 0);
  for (size_t v = 0; v < observed.size(); ++v) observed[v] = (lidar && (*lidar)[v]) || (camera && (*camera)[v]);
  return observed;
}

OccupancyGrid visibility_grid(const OccupancyGrid& labels, const std::vector<uint8_t>& observed, VisibilityCounts* counts) {
  if (observed.size() != labels.size()) throw Error("the visibility masks do not match the grid");
  OccupancyGrid kinds(labels.dims());
  VisibilityCounts n;
  for (size_t v = 0; v < labels.size(); ++v) {
    const bool occupied = labels.labels()[v] != kEmptyLabel, seen = observed[v] != 0;
    uint8_t& kind = kinds.labels()[v];
    if (occupied && seen) kind = kOccupiedObserved, ++n.occupied_observed;
    else if (occupied) kind = kOccupiedUnobserved, ++n.occupied_unobserved;
    else if (seen) kind = kObservedFree, ++n.observed_free;
  }
  if (counts) *counts = n;
  return kinds;
}

void hide_unobserved(OccupancyGrid& grid, const std::vector<uint8_t>& observed) {
  if (observed.size() != grid.size()) throw Error("the visibility masks do not match the grid");
  for (size_t v = 0; v < grid.size(); ++v)
    if (!observed[v]) grid.labels()[v] = kEmptyLabel;
}

std::string observed_by(const OccupancyGrid& masks, size_t v) {
  const std::vector<uint8_t>* lidar = masks.mask(kLidar);
  const std::vector<uint8_t>* camera = masks.mask(kCamera);
  if (!lidar && !camera) return {};
  const bool by_lidar = lidar && (*lidar)[v], by_camera = camera && (*camera)[v];
  if (by_lidar && by_camera) return "LiDAR and camera";
  if (by_lidar) return "LiDAR";
  if (by_camera) return "camera";
  return "neither";
}

}  // namespace wildocc
