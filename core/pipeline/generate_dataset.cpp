#include "core/pipeline/generate_dataset.h"

#include <chrono>
#include <nlohmann/json.hpp>

#include "core/common/atomic_file.h"
#include "core/rellis/dataset.h"
#include "core/rellis/sequence.h"

namespace wildocc {
namespace fs = std::filesystem;

namespace {
void write_run_manifest(const fs::path& out, const DatasetSelection& d, const GtConfig& c, const Ontology& ontology,
                        const DatasetGenerateReport& r) {
  nlohmann::json sequences = nlohmann::json::array();
  for (const auto& s : r.sequences)
    sequences.push_back({{"name", s.name}, {"folder", s.name}, {"scans_selected", s.scans_selected},
                         {"scans_written", s.report.scans_written}, {"scans_skipped", s.report.scans_skipped},
                         {"windows", s.report.windows.size()}, {"seconds", s.report.seconds},
                         {"scans_per_second", s.report.seconds > 0 ? s.report.scans_written / s.report.seconds : 0.0}});
  const nlohmann::json manifest = {{"tool", "wildocc generate"}, {"input", d.text}, {"root", d.root.string()},
                                   {"split", d.split_file ? d.split_file->string() : ""}, {"config_hash", c.hash(ontology)},
                                   {"config", nlohmann::json::parse(c.to_json())}, {"sequences", sequences},
                                   {"seconds", r.seconds}};
  write_file_atomically(out / "manifest.json", manifest.dump(2));
}
}  // namespace

DatasetGenerateReport generate_dataset(const DatasetSelection& d, const fs::path& out, const GtConfig& config,
                                       const Ontology& ontology, Progress& progress, OnConfigChange on_change) {
  const auto start = std::chrono::steady_clock::now();
  DatasetGenerateReport report;
  if (on_change == OnConfigChange::Refuse)  // every sequence checked before any is generated
    for (size_t i = 0; i < d.sequences.size(); ++i)
      refuse_other_config(d.open(i, ontology), out / d.sequences[i].name, config, d.sequences[i].frames);
  fs::create_directories(out);
  for (size_t i = 0; i < d.sequences.size(); ++i) {
    const Sequence seq = d.open(i, ontology);
    const size_t selected = d.scans_of(i, seq).size();  // checks the split against the scans
    SequenceGenerateReport s{d.sequences[i].name, selected, {}};
    s.report = generate_ground_truth(seq, out / d.sequences[i].name, config, progress, std::nullopt, d.sequences[i].frames,
                                    on_change);
    report.sequences.push_back(std::move(s));
    report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    write_run_manifest(out, d, config, ontology, report);  // after each sequence: an interrupted run says how far it got
  }
  return report;
}

}  // namespace wildocc
