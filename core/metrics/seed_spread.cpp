#include "core/metrics/seed_spread.h"

#include <cmath>
#include <cstdio>

namespace wildocc {

SeedSpread seed_spread(const std::vector<double>& values) {
  SeedSpread s;
  s.count = values.size();
  if (values.empty()) return s;
  for (double v : values) s.mean += v;
  s.mean /= static_cast<double>(values.size());
  if (values.size() < 2) return s;
  double squares = 0;
  for (double v : values) squares += (v - s.mean) * (v - s.mean);
  s.spread = std::sqrt(squares / static_cast<double>(values.size() - 1));
  return s;
}

bool exceeds_spread(const SeedSpread& a, const SeedSpread& b) {
  return std::abs(a.mean - b.mean) > a.spread + b.spread + 1e-9;  // equal rows (a 0 spread each) do not differ
}

std::string format_spread(const SeedSpread& s, double scale) {
  char text[48];
  if (s.count < 2)
    std::snprintf(text, sizeof text, "%.2f", scale * s.mean);
  else
    std::snprintf(text, sizeof text, "%.2f ± %.2f", scale * s.mean, scale * s.spread);
  return text;
}

}  // namespace wildocc
