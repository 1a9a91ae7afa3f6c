// Split lists (core/rellis/dataset.h): read_split_list, then the same list as
// ROOT@pt_fuzz.lst through select_dataset over a root with one sequence.
#include "core/ontology/ontology.h"
#include "core/rellis/dataset.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace wildocc;
  namespace fs = std::filesystem;
  static const fs::path root = [] {
    (void)fuzz::minimal_sequence("split-root/00000");
    return fuzz::scratch() / "split-root";
  }();
  const fs::path list = root / "pt_fuzz.lst";
  fuzz::write_bytes(list, fuzz::as_view(data, size));
  fuzz::refusal_is_fine([&] {
    const SplitFrames frames = read_split_list(list);
    if (frames.empty()) __builtin_trap();  // "names no scans" is refused
  });
  fuzz::refusal_is_fine([&] {
    const DatasetSelection selection = select_dataset(root.string() + "@pt_fuzz.lst");
    for (size_t i = 0; i < selection.sequences.size(); ++i) {
      const Sequence seq = selection.open(i, Ontology::default_ontology());
      for (size_t scan : selection.scans_of(i, seq))
        if (scan >= seq.size()) __builtin_trap();
    }
  });
  return 0;
}
