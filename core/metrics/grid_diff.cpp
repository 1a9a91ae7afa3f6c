#include "core/metrics/grid_diff.h"

#include "core/common/error.h"
#include "core/ontology/ontology.h"

namespace wildocc {

OccupancyGrid diff_grids(const OccupancyGrid& reference, const OccupancyGrid& other, DiffCounts* counts) {
  if (reference.dims() != other.dims()) throw Error("cannot compare grids of different sizes");
  OccupancyGrid diff(reference.dims());
  for (size_t v = 0; v < reference.size(); ++v) {
    const uint8_t r = reference.labels()[v], o = other.labels()[v];
    if (r == kIgnore) continue;
    const bool ro = r != kEmpty, oo = o != kEmpty && o != kIgnore;
    DiffKind kind = kDiffNone;
    if (ro && oo) kind = r == o ? kDiffSame : kDiffOtherClass;
    else if (ro) kind = kDiffMissing;
    else if (oo) kind = kDiffExtra;
    diff.labels()[v] = kind;
    if (counts) ++counts->count[kind];
  }
  return diff;
}

}  // namespace wildocc
