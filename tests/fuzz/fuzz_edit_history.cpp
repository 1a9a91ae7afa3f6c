// read_edit_history (core/editing/edit_history.h): DIR/.wildocc/history.bin.
// An accepted history must survive a write and a read unchanged.
#include "core/common/atomic_file.h"
#include "core/editing/edit_history.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace wildocc;
  const auto file = fuzz::write_input("history.bin", data, size);
  fuzz::refusal_is_fine([&] {
    const EditHistory history = read_edit_history(file);
    for (const EditStep& step : history.steps)
      for (const auto& part : step.parts)
        if (part.provenance_before.size() != part.edit.size() || part.provenance_after.size() != part.edit.size())
          __builtin_trap();
    // What is written back reads back and writes the same bytes again.
    const auto once = fuzz::scratch() / "history-once.bin", twice = fuzz::scratch() / "history-twice.bin";
    write_edit_history(once, history);
    write_edit_history(twice, read_edit_history(once));
    if (read_file(once) != read_file(twice)) __builtin_trap();
  });
  return 0;
}
