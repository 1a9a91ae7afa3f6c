#pragma once
// The pictures `wildocc eval --plot` and `wildocc bench generate --plot` ask
// for (issue 42), drawn with Qt's painter into an image: the per-class IoU
// bars beside the row-normalised confusion matrix, in the ontology's class
// colours; and a run's stage times as bars. Inputs are the JSON the CLI
// writes (eval --json; {"title", "stages": {name: seconds}}).
#include <QImage>
#include <QString>
#include <nlohmann/json_fwd.hpp>

namespace wildocc {

class Ontology;

// Throws std::exception for JSON without the keys eval --json writes.
QImage eval_chart(const nlohmann::json& eval, const Ontology& ontology, const QString& title);
QImage stages_chart(const nlohmann::json& stages);

}  // namespace wildocc
