// A .npz (zip of .npy members, libzip) through the three readers that take
// one: read_npz (core/formats/npz.h), the pipeline's vote side file
// (core/formats/vote_side_file.h) against a fixed generated grid, and the
// edited labels' provenance side file (core/editing/edited_labels.h).
#include "core/editing/edited_labels.h"
#include "core/formats/npz.h"
#include "core/formats/vote_side_file.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace wildocc;
  namespace fs = std::filesystem;
  static const fs::path dir = fuzz::fresh_dir("npz");
  static const OccupancyGrid generated = fuzz::small_generated_grid();
  const fs::path file = provenance_path(dir, 0);
  fuzz::write_bytes(file, fuzz::as_view(data, size));
  fuzz::refusal_is_fine([&] {
    for (const auto& [name, array] : read_npz(file))
      if (array.element_count() * array.item_size() != array.data.size()) __builtin_trap();
  });
  fuzz::refusal_is_fine([&] {
    const VoteSideFile v = read_vote_side_file(file, generated);
    if (v.confidence.size() != generated.occupied_count() || v.nearest_distance.size() != v.confidence.size()) __builtin_trap();
    for (uint32_t voxel = 0; voxel < generated.size(); voxel += 7) (void)v.row_of(voxel);
  });
  fuzz::refusal_is_fine([&] {
    const auto provenance = read_provenance(dir, 0, generated.size());
    if (provenance.size() != generated.size()) __builtin_trap();
  });
  return 0;
}
