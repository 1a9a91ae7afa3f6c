#pragma once
// `wildocc generate ROOT[@split] --out OUT`: the pipeline over every selected
// sequence of a dataset, each into OUT/<seq>/ (its own grid.yaml and
// manifest.json, so it resumes and opens in the studio like a one-sequence
// run), and one run manifest OUT/manifest.json listing them all. Windows are
// cut per sequence, so none straddles two sequences.
#include <filesystem>
#include <string>
#include <vector>

#include "core/pipeline/generate.h"

namespace wildocc {

struct DatasetSelection;
class Ontology;

struct SequenceGenerateReport {
  std::string name;
  size_t scans_selected = 0;
  GenerateReport report;
};

struct DatasetGenerateReport {
  std::vector<SequenceGenerateReport> sequences;
  double seconds = 0;
};

DatasetGenerateReport generate_dataset(const DatasetSelection& selection, const std::filesystem::path& out,
                                       const GtConfig& config, const Ontology& ontology, Progress& progress,
                                       OnConfigChange on_change = OnConfigChange::Rewrite);

}  // namespace wildocc
