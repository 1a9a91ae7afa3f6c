// read_review_progress (core/editing/review_progress.h): DIR/.wildocc/review.json.
#include "core/editing/review_progress.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace wildocc;
  const auto file = fuzz::write_input("review.json", data, size);
  fuzz::refusal_is_fine([&] {
    const ReviewProgress progress = read_review_progress(file);
    const auto again = fuzz::scratch() / "review-again.json";
    write_review_progress(again, progress);
    if (!(read_review_progress(again) == progress)) __builtin_trap();
  });
  return 0;
}
