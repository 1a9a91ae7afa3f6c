#pragma once
// Results over several seeds: the mean and the sample standard deviation, and
// whether two rows differ by more than their spreads (issue 13: every row of
// the learning and ablation tables from >= 3 seeds).
#include <string>
#include <vector>

namespace wildocc {

struct SeedSpread {
  double mean = 0, spread = 0;  // spread: sample standard deviation (0 for one value)
  size_t count = 0;
};

SeedSpread seed_spread(const std::vector<double>& values);

// |a.mean - b.mean| > a.spread + b.spread: the difference is larger than the
// seeds' own scatter (a conservative test; with one seed each, any difference
// beyond rounding).
bool exceeds_spread(const SeedSpread& a, const SeedSpread& b);

// "70.70 ± 2.70" (one value: "70.70"); values scaled by `scale`.
std::string format_spread(const SeedSpread& s, double scale = 1.0);

}  // namespace wildocc
