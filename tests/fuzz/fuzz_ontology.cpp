// Ontology::parse (core/ontology/ontology.h), the YAML of raw and occupancy
// classes; an accepted ontology is then queried the way every reader does.
#include "core/ontology/ontology.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace wildocc;
  fuzz::refusal_is_fine([&] {
    const Ontology o = Ontology::parse(fuzz::as_view(data, size), "fuzz-ontology.yaml");
    for (const RawClass& c : o.raw_classes()) {
      if (o.find_raw(c.id) == nullptr || o.find_raw(c.name) == nullptr) __builtin_trap();
      (void)o.to_occupancy(c.id);
    }
    for (const OccupancyClass& c : o.occupancy_classes())
      if (o.find_occupancy(c.id) == nullptr || o.find_occupancy(c.name) == nullptr) __builtin_trap();
    for (unsigned id = 0; id < 65536; id += 257) (void)o.to_occupancy(static_cast<uint16_t>(id));
    (void)o.evaluated_ids();
  });
  return 0;
}
