// read_occupancy (core/formats/occupancy_io.h) on a .npy of (n, 4) int64 rows,
// as the three formats that use one: wildocc, nuscenes (z first) and the
// published wildocc-v1 (raw ids, os1 frame), into the paper's grid.
#include "core/formats/occupancy_io.h"
#include "core/ontology/ontology.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace wildocc;
  static const GridSpec paper = GridSpec::paper_default();
  const Ontology& ontology = Ontology::default_ontology();
  const auto file = fuzz::write_input("000000.npy", data, size);
  for (OccupancyFormat format : {OccupancyFormat::WildOcc, OccupancyFormat::NuScenes, OccupancyFormat::WildOccV1})
    fuzz::refusal_is_fine([&] {
      const OccupancyGrid grid = read_occupancy(file, format, paper, ontology);
      if (grid.dims() != paper.dims) __builtin_trap();
      for (uint8_t label : grid.labels())
        if (label != kEmpty && label != kIgnore && !ontology.is_known_occupancy(label)) __builtin_trap();
    });
  return 0;
}
