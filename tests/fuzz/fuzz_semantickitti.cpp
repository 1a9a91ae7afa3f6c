// read_occupancy (core/formats/occupancy_io.h) on SemanticKITTI voxels into
// fuzz::small_grid(): the input packs up to four files (fuzz::unpack_parts):
// NNNNNN.label (uint16 a voxel), .bin, .invalid, .occluded (bit-packed, MSB first).
#include "core/formats/occupancy_io.h"
#include "core/ontology/ontology.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace wildocc;
  namespace fs = std::filesystem;
  static const GridSpec spec = fuzz::small_grid();
  static const char* const kExtensions[4] = {".label", ".bin", ".invalid", ".occluded"};
  const fs::path dir = fuzz::fresh_dir("kitti");
  const auto parts = fuzz::unpack_parts(fuzz::as_view(data, size), 4);
  for (size_t n = 0; n < 4; ++n)
    if (parts[n]) fuzz::write_bytes(dir / (std::string("000000") + kExtensions[n]), *parts[n]);
  // The CLI may name any of the four files; the reader takes the stem of each.
  for (const char* named : {".label", ".bin"})
    fuzz::refusal_is_fine([&] {
      const OccupancyGrid grid =
          read_occupancy(dir / (std::string("000000") + named), OccupancyFormat::SemanticKitti, spec, Ontology::default_ontology());
      if (grid.dims() != spec.dims) __builtin_trap();
      for (const auto& [name, mask] : grid.masks())
        if (mask.size() != grid.size()) __builtin_trap();
    });
  return 0;
}
