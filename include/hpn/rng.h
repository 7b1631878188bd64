// hpn/rng.h: seeded random draws that give the same numbers on every platform.
//
// Every random choice in hpn takes a std::mt19937_64& (whose output sequence the C++
// standard fixes). The standard distributions are not fixed across library vendors,
// so hpn draws through these few functions instead: same seed, same bytes.
//
//   std::mt19937_64 rng(hpn::DeriveSeed(seed, episode_index));
//   double eps = hpn::StandardNormal(rng);
#ifndef HPN_RNG_H_
#define HPN_RNG_H_

#include <cstdint>
#include <random>
#include <utility>
#include <vector>

namespace hpn {

// A seed for an independent stream `stream` of a run seeded with `seed` (SplitMix64),
// so parallel or reordered work still draws the same numbers.
uint64_t DeriveSeed(uint64_t seed, uint64_t stream);

// Uniform on [0, 1), 53 random bits.
double Uniform01(std::mt19937_64& rng);

// Uniform on [low, high).
double Uniform(std::mt19937_64& rng, double low, double high);

// Uniform integer in [0, n), without modulo bias. n must be positive.
uint64_t UniformIndex(std::mt19937_64& rng, uint64_t n);

// `count` indices drawn uniformly from [0, n) with replacement (a minibatch). n > 0.
std::vector<int64_t> SampleWithReplacement(uint64_t n, int64_t count, std::mt19937_64& rng);

// Standard normal draw (Box-Muller, one value per call).
double StandardNormal(std::mt19937_64& rng);

// k values of one attribute, one per stratum of [low, high), in a random order: spread
// over the range, so no two of them are alike by chance (operator habits are drawn so).
std::vector<double> Stratified(int k, double low, double high, std::mt19937_64& rng);

// Fisher-Yates shuffle in place.
template <typename T>
void Shuffle(std::vector<T>& values, std::mt19937_64& rng) {
  for (size_t i = values.size(); i > 1; --i) {
    const size_t j = static_cast<size_t>(UniformIndex(rng, i));
    std::swap(values[i - 1], values[j]);
  }
}

}  // namespace hpn

#endif  // HPN_RNG_H_
