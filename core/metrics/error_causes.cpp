#include "core/metrics/error_causes.h"

#include <tbb/parallel_for.h>

#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/common/error.h"
#include "core/grid/occupancy_grid.h"
#include "core/ontology/ontology.h"

namespace wildocc {

namespace {

constexpr ErrorCause kReported[] = {ErrorCause::kMissing, ErrorCause::kUnobservable, ErrorCause::kExtraBeside,
                                    ErrorCause::kExtraAway, ErrorCause::kWrongClass};

bool occupied(uint8_t label) { return label != kEmpty && label != kIgnore; }

// A truth surface among the 26 neighbours of (i, j, k).
bool truth_surface_beside(const OccupancyGrid& truth, int i, int j, int k) {
  for (int di = -1; di <= 1; ++di)
    for (int dj = -1; dj <= 1; ++dj)
      for (int dk = -1; dk <= 1; ++dk) {
        if (!(di || dj || dk) || !truth.contains(i + di, j + dj, k + dk)) continue;
        if (occupied(truth.at(i + di, j + dj, k + dk))) return true;
      }
  return false;
}

ErrorCause cause_of(const OccupancyGrid& truth, uint8_t t, uint8_t g, bool seen, int i, int j, int k) {
  if (t == kIgnore) return ErrorCause::kNone;
  if (g == kIgnore) g = kEmpty;
  if (t == g) return t == kEmpty ? ErrorCause::kNone : ErrorCause::kRight;
  if (g == kEmpty) return seen ? ErrorCause::kMissing : ErrorCause::kUnobservable;
  if (t == kEmpty) return truth_surface_beside(truth, i, j, k) ? ErrorCause::kExtraBeside : ErrorCause::kExtraAway;
  return ErrorCause::kWrongClass;
}

double share(uint64_t part, uint64_t whole) { return whole ? 100.0 * static_cast<double>(part) / static_cast<double>(whole) : 0.0; }

}  // namespace

const char* error_cause_name(ErrorCause cause) {
  switch (cause) {
    case ErrorCause::kNone: return "none";
    case ErrorCause::kMissing: return "missing";
    case ErrorCause::kUnobservable: return "unobservable";
    case ErrorCause::kExtraBeside: return "extra_beside";
    case ErrorCause::kExtraAway: return "extra_away";
    case ErrorCause::kWrongClass: return "wrong_class";
    case ErrorCause::kRight: return "right";
  }
  return "?";
}

std::vector<uint8_t> error_cause_grid(const OccupancyGrid& truth, const OccupancyGrid& generated,
                                      const std::vector<uint8_t>& observed) {
  if (truth.dims() != generated.dims())
    throw Error("error causes: the generated grid's size differs from the truth's");
  if (observed.size() != truth.size()) throw Error("error causes: the observed mask's size differs from the truth's");
  std::vector<uint8_t> causes(truth.size(), 0);
  // Not a structured binding: clang 14 cannot capture one in the lambda.
  const int nx = truth.dims()[0], ny = truth.dims()[1], nz = truth.dims()[2];
  // Each x slice writes only its own voxels: the result does not depend on the thread count.
  tbb::parallel_for(0, nx, [&](int i) {
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k) {
        const size_t v = truth.index(i, j, k);
        const uint8_t t = truth.labels()[v], g = generated.labels()[v];
        if (t == kEmpty && g == kEmpty) continue;
        causes[v] = static_cast<uint8_t>(cause_of(truth, t, g, observed[v] != 0, i, j, k));
      }
  });
  return causes;
}

void ErrorCauseTable::add(const OccupancyGrid& truth, const OccupancyGrid& generated, const std::vector<uint8_t>& observed,
                          const std::vector<uint8_t>* only) {
  const std::vector<uint8_t> causes = error_cause_grid(truth, generated, observed);
  if (only && only->size() != causes.size()) throw Error("error causes: the mask's size differs from the truth's");
  for (size_t v = 0; v < causes.size(); ++v) {
    const auto cause = static_cast<ErrorCause>(causes[v]);
    if (cause == ErrorCause::kNone || cause == ErrorCause::kRight || (only && !(*only)[v])) continue;
    const bool extra = cause == ErrorCause::kExtraBeside || cause == ErrorCause::kExtraAway;
    ++counts_[extra ? generated.labels()[v] : truth.labels()[v]][causes[v]];
  }
  ++scans_;
}

void ErrorCauseTable::merge(const ErrorCauseTable& other) {
  for (size_t c = 0; c < counts_.size(); ++c)
    for (int n = 0; n < kErrorCauseCount; ++n) counts_[c][n] += other.counts_[c][n];
  scans_ += other.scans_;
}

uint64_t ErrorCauseTable::total(ErrorCause cause) const {
  uint64_t sum = 0;
  for (const auto& row : counts_) sum += row[static_cast<int>(cause)];
  return sum;
}

uint64_t ErrorCauseTable::wrong() const {
  uint64_t sum = 0;
  for (ErrorCause c : kReported) sum += total(c);
  return sum;
}

std::string format_error_cause_table(const ErrorCauseTable& table, const Ontology& ontology) {
  std::ostringstream out;
  out << "\nwrong voxels by cause (missing/unobservable/wrong class: the truth's class; extra: the generated class)\n";
  out << "class          missing  unobservable  extra beside    extra away   wrong class\n";
  char line[160];
  for (const auto& cls : ontology.occupancy_classes()) {
    if (!occupied(cls.id)) continue;
    std::snprintf(line, sizeof line, "%-9s", cls.name.c_str());
    out << line;
    for (ErrorCause c : kReported) {
      std::snprintf(line, sizeof line, " %13llu", static_cast<unsigned long long>(table.at(cls.id, c)));
      out << line;
    }
    out << "\n";
  }
  const uint64_t wrong = table.wrong();
  std::snprintf(line, sizeof line, "%-9s", "all");
  out << line;
  for (ErrorCause c : kReported) {
    std::snprintf(line, sizeof line, " %13llu", static_cast<unsigned long long>(table.total(c)));
    out << line;
  }
  out << "\n" << std::string(9, ' ');
  for (ErrorCause c : kReported) {
    std::snprintf(line, sizeof line, " %12.1f%%", share(table.total(c), wrong));
    out << line;
  }
  out << "\n";
  return out.str();
}

std::string error_cause_json(const ErrorCauseTable& table, const Ontology& ontology) {
  nlohmann::json classes = nlohmann::json::object(), totals = nlohmann::json::object();
  for (const auto& cls : ontology.occupancy_classes()) {
    if (!occupied(cls.id)) continue;
    nlohmann::json row = nlohmann::json::object();
    for (ErrorCause c : kReported) row[error_cause_name(c)] = table.at(cls.id, c);
    classes[cls.name] = row;
  }
  for (ErrorCause c : kReported) totals[error_cause_name(c)] = table.total(c);
  return nlohmann::json{{"wrong_voxels", table.wrong()}, {"by_cause", totals}, {"by_class", classes}}.dump(2);
}

}  // namespace wildocc
