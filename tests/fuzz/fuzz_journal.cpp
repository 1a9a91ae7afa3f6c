// read_journal (core/editing/edited_labels.h): DIR/.journal/NNNNNN.edits, the
// unsaved edits replayed after a crash, for a grid of fuzz::small_grid().
#include "core/editing/edited_labels.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace wildocc;
  static const size_t voxels = fuzz::small_grid().voxel_count();
  const auto file = fuzz::write_input("000000.edits", data, size);
  fuzz::refusal_is_fine([&] {
    const Journal journal = read_journal(file, voxels);
    for (const auto& e : journal.entries)
      if (e.voxel >= voxels) __builtin_trap();  // the studio indexes the grid with it
  });
  return 0;
}
