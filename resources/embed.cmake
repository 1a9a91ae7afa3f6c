# Writes INPUT as a C++ string constant into OUTPUT (wildocc::embedded_default_ontology).
file(READ ${INPUT} content)
file(WRITE ${OUTPUT} "// Generated from ${INPUT}; do not edit.\n#include <string_view>\nnamespace wildocc {\nextern const std::string_view embedded_default_ontology;\nconst std::string_view embedded_default_ontology = R\"wildocc_embed(${content})wildocc_embed\";\n}  // namespace wildocc\n")
