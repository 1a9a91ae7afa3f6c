// What the subcommands of both CLI executables share: --grid and --ontology.
#include "app/cli/commands.h"
#include "core/grid/grid_spec.h"
#include "core/ontology/ontology.h"

namespace wildocc::cli {

GridSpec grid_from(const std::optional<std::string>& grid) {
  return grid ? GridSpec::from_name_or_file(*grid) : GridSpec::paper_default();
}

const Ontology& ontology_from(const std::optional<std::filesystem::path>& ontology_file) {
  static std::optional<Ontology> loaded;
  if (!ontology_file) return Ontology::default_ontology();
  loaded = Ontology::load(*ontology_file);
  return *loaded;
}

}  // namespace wildocc::cli
