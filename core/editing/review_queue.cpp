#include "core/editing/review_queue.h"

#include <algorithm>

namespace wildocc {

std::vector<ReviewItem> low_confidence_voxels(const std::vector<uint32_t>& rows, const std::vector<float>& confidence,
                                              float threshold) {
  std::vector<ReviewItem> out;
  for (size_t r = 0; r < std::min(rows.size(), confidence.size()); ++r)
    if (confidence[r] < threshold) out.push_back({rows[r], confidence[r]});
  std::stable_sort(out.begin(), out.end(), [](const ReviewItem& a, const ReviewItem& b) { return a.confidence < b.confidence; });
  return out;
}

}  // namespace wildocc
