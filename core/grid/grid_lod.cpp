#include "core/grid/grid_lod.h"

#include <tbb/parallel_for.h>

#include <algorithm>

#include "core/common/error.h"

namespace wildocc {

CoarseGrid coarsen(const OccupancyGrid& grid, const GridSpec& spec, const VoxelFilter& filter, int factor) {
  if (factor < 1) throw Error("coarsening factor must be at least 1");
  CoarseGrid out;
  out.spec = spec;
  out.spec.voxel_size = spec.voxel_size * factor;
  for (int a = 0; a < 3; ++a) out.spec.dims[a] = (spec.dims[a] + factor - 1) / factor;
  out.grid = OccupancyGrid(out.spec.dims);
  const VoxelIndex& d = spec.dims;
  tbb::parallel_for(0, out.spec.dims[0], [&](int ci) {
    std::array<uint16_t, 256> votes{};
    for (int cj = 0; cj < out.spec.dims[1]; ++cj)
      for (int ck = 0; ck < out.spec.dims[2]; ++ck) {
        votes.fill(0);
        for (int i = ci * factor; i < std::min(d[0], (ci + 1) * factor); ++i)
          for (int j = cj * factor; j < std::min(d[1], (cj + 1) * factor); ++j)
            for (int k = ck * factor; k < std::min(d[2], (ck + 1) * factor); ++k) {
              const uint8_t label = grid.at(i, j, k);
              if (filter.shows(label, i, j, k)) ++votes[label];
            }
        const auto best = std::max_element(votes.begin(), votes.end());
        if (*best > 0) out.grid.set(ci, cj, ck, static_cast<uint8_t>(best - votes.begin()));
      }
  });
  return out;
}

}  // namespace wildocc
