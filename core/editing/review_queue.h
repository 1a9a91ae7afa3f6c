#pragma once
// The review queue: the voxels whose KNN vote was least sure, for a person
// to look at first.
#include <cstdint>
#include <vector>

namespace wildocc {

struct ReviewItem {
  uint32_t voxel;  // linear index
  float confidence;
};

// `rows`: the linear index of each row of the generated grid (file order);
// `confidence`: the row's winning votes / k. Sorted by confidence, least sure first.
std::vector<ReviewItem> low_confidence_voxels(const std::vector<uint32_t>& rows, const std::vector<float>& confidence,
                                              float threshold);

}  // namespace wildocc
