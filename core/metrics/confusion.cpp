#include "core/metrics/confusion.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "core/common/error.h"
#include "core/grid/occupancy_grid.h"
#include "core/ontology/ontology.h"

namespace wildocc {

void ConfusionMatrix::add(const OccupancyGrid& truth, const OccupancyGrid& prediction, const std::vector<uint8_t>* mask) {
  if (truth.dims() != prediction.dims()) throw Error("truth and prediction grids differ in size");
  if (mask && mask->size() != truth.size()) throw Error("mask size differs from the grid");
  const auto& t = truth.labels();
  const auto& p = prediction.labels();
  // Most voxels are empty in both: counted in a register, not by incrementing
  // one cell of the matrix millions of times in a row (each increment waits
  // for the last; perf: this loop was 23 % of an 80-scan eval).
  static_assert(kEmpty == 0);
  uint64_t both_empty = 0;
  for (size_t v = 0; v < t.size(); ++v) {
    const uint8_t tv = t[v];
    if (tv == kIgnore || (mask && !(*mask)[v])) continue;
    if (p[v] == kIgnore) ++ignored_[tv];
    const uint8_t pv = p[v] == kIgnore ? kEmpty : p[v];
    if ((tv | pv) == 0) {
      ++both_empty;
      continue;
    }
    ++cm_[index(tv, pv)];
  }
  cm_[index(kEmpty, kEmpty)] += both_empty;
}

void ConfusionMatrix::unmerge(const ConfusionMatrix& other) {
  for (size_t n = 0; n < cm_.size(); ++n) {
    if (other.cm_[n] > cm_[n]) throw Error("confusion matrix: taking back counts that were never added");
    cm_[n] -= other.cm_[n];
  }
  for (size_t t = 0; t < ignored_.size(); ++t) {
    if (other.ignored_[t] > ignored_[t]) throw Error("confusion matrix: taking back counts that were never added");
    ignored_[t] -= other.ignored_[t];
  }
}

uint64_t ConfusionMatrix::total() const { return std::accumulate(cm_.begin(), cm_.end(), uint64_t{0}); }

namespace {
struct GeometryCounts {
  uint64_t tp = 0, fp = 0, fn = 0;
};
GeometryCounts geometry_counts(const std::vector<uint64_t>& cm) {
  GeometryCounts g;
  for (int t = 0; t < 256; ++t)
    for (int p = 0; p < 256; ++p) {
      const uint64_t n = cm[static_cast<size_t>(t) * 256 + static_cast<size_t>(p)];
      const bool to = t != kEmpty, po = p != kEmpty;
      g.tp += (to && po) ? n : 0;
      g.fp += (!to && po) ? n : 0;
      g.fn += (to && !po) ? n : 0;
    }
  return g;
}
double ratio(uint64_t a, uint64_t b) {
  return b ? static_cast<double>(a) / static_cast<double>(b) : std::numeric_limits<double>::quiet_NaN();
}
}  // namespace

double ConfusionMatrix::geometry_iou() const {
  const GeometryCounts g = geometry_counts(cm_);
  return ratio(g.tp, g.tp + g.fp + g.fn);
}

double ConfusionMatrix::ignore_share_of_occupied() const {
  const GeometryCounts g = geometry_counts(cm_);
  uint64_t ignored = 0;
  for (int t = 1; t < 256; ++t) ignored += ignored_[static_cast<size_t>(t)];
  return ratio(ignored, g.tp + g.fn);
}

double ConfusionMatrix::geometry_iou_ignore_occupied() const {
  GeometryCounts g = geometry_counts(cm_);
  uint64_t ignored_occupied = 0;
  for (int t = 1; t < 256; ++t) ignored_occupied += ignored_[static_cast<size_t>(t)];
  g.tp += ignored_occupied, g.fn -= ignored_occupied, g.fp += ignored_[kEmpty];
  return ratio(g.tp, g.tp + g.fp + g.fn);
}

double ConfusionMatrix::class_iou(uint8_t c) const {
  uint64_t row = 0, col = 0;
  for (int o = 0; o < 256; ++o) {
    row += cm_[index(c, static_cast<uint8_t>(o))];
    col += cm_[index(static_cast<uint8_t>(o), c)];
  }
  const uint64_t tp = cm_[index(c, c)];
  const uint64_t denominator = row + col - tp;
  return denominator ? static_cast<double>(tp) / static_cast<double>(denominator) : std::numeric_limits<double>::quiet_NaN();
}

double ConfusionMatrix::miou(const std::vector<uint8_t>& classes) const {
  double sum = 0;
  int n = 0;
  for (uint8_t c : classes)
    if (double iou = class_iou(c); !std::isnan(iou)) {
      sum += iou;
      ++n;
    }
  return n ? sum / n : std::numeric_limits<double>::quiet_NaN();
}

size_t ConfusionMatrix::miou_class_count(const std::vector<uint8_t>& classes) const {
  return static_cast<size_t>(std::count_if(classes.begin(), classes.end(), [&](uint8_t c) { return !std::isnan(class_iou(c)); }));
}

}  // namespace wildocc
