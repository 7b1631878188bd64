#include "hpn/rng.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "hpn/internal/check.h"

namespace hpn {

uint64_t DeriveSeed(uint64_t seed, uint64_t stream) {
  // SplitMix64 of (seed, stream): consecutive streams give unrelated seeds.
  uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

double Uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

double Uniform(std::mt19937_64& rng, double low, double high) {
  return low + (high - low) * Uniform01(rng);
}

uint64_t UniformIndex(std::mt19937_64& rng, uint64_t n) {
  if (n == 0) internal::ThrowInvalidArgument("UniformIndex", "n is 0, but must be positive.");
  // Rejection sampling: draws below `limit` map evenly onto [0, n).
  const uint64_t limit = UINT64_MAX - UINT64_MAX % n;
  uint64_t draw;
  do {
    draw = rng();
  } while (draw >= limit);
  return draw % n;
}

std::vector<int64_t> SampleWithReplacement(uint64_t n, int64_t count, std::mt19937_64& rng) {
  std::vector<int64_t> indices(static_cast<size_t>(std::max<int64_t>(count, 0)));
  for (int64_t& i : indices) i = static_cast<int64_t>(UniformIndex(rng, n));
  return indices;
}

double StandardNormal(std::mt19937_64& rng) {
  // 1 - U lies in (0, 1], so the log is finite.
  const double u1 = 1.0 - Uniform01(rng);
  const double u2 = Uniform01(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

std::vector<double> Stratified(int k, double low, double high, std::mt19937_64& rng) {
  std::vector<double> values(static_cast<size_t>(std::max(k, 0)));
  for (int i = 0; i < k; ++i) values[i] = low + (high - low) * (i + Uniform01(rng)) / k;
  Shuffle(values, rng);
  return values;
}

}  // namespace hpn
