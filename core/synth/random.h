#pragma once
// Counter-based randomness: every draw is a pure function of (seed, stream,
// index), so parallel generation is deterministic whatever the thread count.
#include <cmath>
#include <cstdint>

namespace wildocc::synth {

inline uint64_t mix64(uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

inline uint64_t hash_combine(uint64_t a, uint64_t b) { return mix64(a ^ (mix64(b) + 0x632BE59BD9B4E019ull)); }

// A small sequential generator seeded from a hash; one per work item.
class Rng {
 public:
  explicit Rng(uint64_t seed) : state_(mix64(seed)) {}
  Rng(uint64_t seed, uint64_t stream, uint64_t index = 0) : state_(hash_combine(hash_combine(seed, stream), index)) {}
  uint64_t next() { return mix64(state_++); }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  bool chance(double p) { return uniform() < p; }
  double normal() {
    const double u1 = uniform() + 1e-300, u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }

 private:
  uint64_t state_;
};

// Smooth 2D value noise in [-1, 1] with a quintic fade; wavelength 1.
double value_noise(uint64_t seed, double x, double y);
// Sum of octaves: amplitude halves, frequency doubles.
double fractal_noise(uint64_t seed, double x, double y, int octaves);

}  // namespace wildocc::synth
