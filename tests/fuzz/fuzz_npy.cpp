// parse_npy (core/formats/npy.h), from memory. What it accepts must survive
// serialize_npy → parse_npy unchanged (the writer's files are the reader's).
#include "core/formats/npy.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace wildocc;
  fuzz::refusal_is_fine([&] {
    const NpyArray a = parse_npy(fuzz::as_view(data, size), "fuzz.npy");
    if (a.element_count() * a.item_size() != a.data.size()) __builtin_trap();
    const NpyArray b = parse_npy(serialize_npy(a), "fuzz-roundtrip.npy");
    if (b.dtype != a.dtype || b.shape != a.shape || b.fortran_order != a.fortran_order || b.data != a.data) __builtin_trap();
    (void)shape_string(a.shape);
  });
  return 0;
}
