// GtConfig::from_yaml_file (core/pipeline/gt_config.h), the ground-truth
// pipeline's config (resources/configs/generate.yaml); an accepted config is
// hashed, printed and resolved against the ontology as `generate` does.
#include "core/ontology/ontology.h"
#include "core/pipeline/gt_config.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace wildocc;
  const auto file = fuzz::write_input("generate.yaml", data, size);
  fuzz::refusal_is_fine([&] {
    const GtConfig c = GtConfig::from_yaml_file(file);
    (void)c.to_json();
    (void)c.hash(Ontology::default_ontology());
    (void)c.ground_raw_ids(Ontology::default_ontology());
    (void)mode_name(c.mode);
    (void)vote_name(c.vote);
  });
  return 0;
}
