// A scan's SemanticKITTI .label words, read the way the studio and the
// pipeline read them: Sequence::load_scan (core/rellis/sequence.h), which
// checks the count against the .bin and the ids against the ontology. The
// .bin beside it has one record per whole or partial label word.
#include <vector>

#include "core/ontology/ontology.h"
#include "core/rellis/layout.h"
#include "core/rellis/scan.h"
#include "core/rellis/sequence.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace wildocc;
  namespace fs = std::filesystem;
  static const fs::path root = fuzz::minimal_sequence("label-seq");
  const uint32_t records = static_cast<uint32_t>((size + 3) / 4);
  std::vector<LidarPoint> points(records, LidarPoint{2.0f, 1.0f, 0.5f, 0.1f});
  if (records > 1) points[1] = LidarPoint{};  // a zero record: labels must still line up with records
  write_scan(root / layout::kScansDir / "000000.bin", points);
  fuzz::write_bytes(root / layout::kLabelsDir / "000000.label", fuzz::as_view(data, size));
  fuzz::refusal_is_fine([&] {
    const Sequence seq = Sequence::open(root, Ontology::default_ontology());
    const Scan scan = seq.load_scan(0);
    if (!scan.labelled || scan.labels.size() != scan.points.size()) __builtin_trap();
    for (uint16_t id : scan.labels)
      if (!seq.ontology().is_known_raw(id)) __builtin_trap();
  });
  return 0;
}
