// read_edit_history (core/editing/edit_history.h): DIR/.wildocc/history.bin.
// An accepted history must survive a write and a read unchanged.
#include <cstring>

#include "core/common/atomic_file.h"
#include "core/common/fnv1a.h"
#include "core/editing/edit_history.h"
#include "tests/fuzz/fuzz_support.h"

namespace {
// The input with its last 8 bytes replaced by the checksum of the rest: the
// checksum refuses nearly every mutation, and the parser behind it must be
// fuzzed too.
std::string with_checksum_fixed(const uint8_t* data, size_t size) {
  std::string bytes(wildocc::fuzz::as_view(data, size));
  if (bytes.size() < 8) return bytes;
  const uint64_t sum = wildocc::fnv1a(bytes.data(), bytes.size() - 8);
  std::memcpy(bytes.data() + bytes.size() - 8, &sum, sizeof sum);
  return bytes;
}

void read_and_round_trip(const std::filesystem::path& file) {
  using namespace wildocc;
  fuzz::refusal_is_fine([&] {
    const EditHistory history = read_edit_history(file, 1u << 20);
    for (const EditStep& step : history.steps)
      for (const auto& part : step.parts) {
        if (part.provenance_before.size() != part.edit.size() || part.provenance_after.size() != part.edit.size())
          __builtin_trap();
        for (const VoxelChange& change : part.edit.changes)
          if (change.index >= 1u << 20) __builtin_trap();  // the overload's range check
      }
    // What is written back reads back and writes the same bytes again.
    const auto once = fuzz::scratch() / "history-once.bin", twice = fuzz::scratch() / "history-twice.bin";
    write_edit_history(once, history);
    write_edit_history(twice, read_edit_history(once));
    if (read_file(once) != read_file(twice)) __builtin_trap();
  });
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  read_and_round_trip(wildocc::fuzz::write_input("history.bin", data, size));
  const std::string fixed = with_checksum_fixed(data, size);
  read_and_round_trip(wildocc::fuzz::write_input("history-fixed.bin", reinterpret_cast<const uint8_t*>(fixed.data()), fixed.size()));
  return 0;
}
