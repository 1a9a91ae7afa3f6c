#include "core/synth/random.h"

namespace wildocc::synth {

namespace {
double lattice(uint64_t seed, int64_t ix, int64_t iy) {
  const uint64_t h = hash_combine(hash_combine(seed, static_cast<uint64_t>(ix)), static_cast<uint64_t>(iy));
  return static_cast<double>(h >> 11) * 0x1.0p-52 - 1.0;
}
double fade(double t) { return t * t * t * (t * (t * 6 - 15) + 10); }
}  // namespace

double value_noise(uint64_t seed, double x, double y) {
  const double fx = std::floor(x), fy = std::floor(y);
  const auto ix = static_cast<int64_t>(fx), iy = static_cast<int64_t>(fy);
  const double u = fade(x - fx), v = fade(y - fy);
  const double a = lattice(seed, ix, iy), b = lattice(seed, ix + 1, iy);
  const double c = lattice(seed, ix, iy + 1), d = lattice(seed, ix + 1, iy + 1);
  return (a + (b - a) * u) * (1 - v) + (c + (d - c) * u) * v;
}

double fractal_noise(uint64_t seed, double x, double y, int octaves) {
  double sum = 0, amplitude = 1, norm = 0;
  for (int o = 0; o < octaves; ++o) {
    sum += amplitude * value_noise(seed + static_cast<uint64_t>(o) * 7919, x, y);
    norm += amplitude;
    amplitude *= 0.5;
    x *= 2.0;
    y *= 2.0;
  }
  return sum / norm;
}

}  // namespace wildocc::synth
