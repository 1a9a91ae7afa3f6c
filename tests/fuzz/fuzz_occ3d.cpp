// read_occupancy (core/formats/occupancy_io.h) on an Occ3D labels.npz
// (uint8 semantics, mask_lidar, mask_camera) into fuzz::small_grid().
#include "core/formats/occupancy_io.h"
#include "core/ontology/ontology.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace wildocc;
  static const GridSpec spec = fuzz::small_grid();
  const auto file = fuzz::write_input("labels.npz", data, size);
  fuzz::refusal_is_fine([&] {
    const OccupancyGrid grid = read_occupancy(file, OccupancyFormat::Occ3D, spec, Ontology::default_ontology());
    if (grid.dims() != spec.dims) __builtin_trap();
    for (const auto& [name, mask] : grid.masks())
      if (mask.size() != grid.size()) __builtin_trap();
  });
  return 0;
}
