#include "tests/fuzz/offocc_fixture.h"

#include "core/common/progress.h"
#include "core/ontology/ontology.h"
#include "core/synth/synth_sequence.h"
#include "tests/fuzz/fuzz_support.h"

namespace wildocc::fuzz {

std::filesystem::path offocc_sequence() {
  static const std::filesystem::path sequence = [] {
    synth::SynthConfig config = synth::SynthConfig::preset("plot");
    config.scans = 1;
    config.lidar.columns = 1024;
    config.write_truth = false;
    config.image_width = 160;
    config.image_height = 100;
    SilentProgress progress;
    const auto report = synth::synthesize(fresh_dir("offocc-root"), config, Ontology::default_ontology(), progress);
    return report.sequence;
  }();
  return sequence;
}

}  // namespace wildocc::fuzz
