// The ordinary (gcc, no libFuzzer) build's use of the harnesses: replay every
// input of a corpus folder through one harness, so each kept finding
// (corpus/*/regression-*) and every seed runs in the normal test suite too.
//   fuzz_replay HARNESS FOLDER
// Each harness source is compiled with LLVMFuzzerTestOneInput renamed to
// wildocc_fuzz_<harness> (CMakeLists.txt); replay_table.cpp, generated, lists
// them. A finding aborts the process (an escaping exception, a crash), which
// fails the test; a refusal is the reader's documented error, swallowed.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "tests/fuzz/replay_table.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: fuzz_replay HARNESS FOLDER\n");
    return 2;
  }
  const wildocc::fuzz::Entry* entry = wildocc::fuzz::find_entry(argv[1]);
  if (!entry) {
    std::fprintf(stderr, "fuzz_replay: no harness %s\n", argv[1]);
    return 2;
  }
  std::vector<std::filesystem::path> inputs;
  for (const auto& file : std::filesystem::directory_iterator(argv[2]))
    if (file.is_regular_file()) inputs.push_back(file.path());
  std::sort(inputs.begin(), inputs.end());
  if (inputs.empty()) {
    std::fprintf(stderr, "fuzz_replay: %s holds no inputs\n", argv[2]);
    return 1;
  }
  for (const auto& input : inputs) {
    std::ifstream in(input, std::ios::binary);
    const std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    std::printf("%s %s (%zu bytes)\n", argv[1], input.filename().c_str(), bytes.size());
    std::fflush(stdout);  // the last line names the input when one aborts
    entry->run(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  }
  std::printf("%s: %zu inputs replayed, none crashed\n", argv[1], inputs.size());
  return 0;
}
