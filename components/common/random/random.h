#pragma once
// Seeded, platform-independent randomness for mqa.
//
// std::uniform_real_distribution and friends are implementation-defined, so
// the same seed can give different numbers on another standard library. Every
// random choice in mqa goes through Rng instead: SplitMix64 seeding and
// xoshiro256** generation, with distributions written out here, so the same
// seed gives the same scene, dataset and numbers on any machine.

#include <cstdint>
#include <string_view>

namespace mqa {

class Rng {
 public:
  explicit Rng(uint64_t seed);

  // Copyable on purpose: a copy continues the same stream independently.
  Rng(const Rng&) = default;
  Rng& operator=(const Rng&) = default;

  // A child stream for a named sub-task, independent of how many numbers this
  // stream has drawn (e.g. Rng(seed).Fork("scene") vs .Fork("questions")).
  Rng Fork(std::string_view purpose) const;
  // A child stream for the i-th item of a collection.
  Rng Fork(uint64_t index) const;

  uint64_t NextU64();
  // Uniform in [0, 1) with 53 random bits.
  double Uniform();
  // Uniform in [lo, hi).
  double Uniform(double lo, double hi);
  // Uniform integer in [lo, hi] (inclusive), unbiased.
  int64_t UniformInt(int64_t lo, int64_t hi);
  // Standard normal by Box-Muller (deterministic, no cached second value).
  double Normal(double mean = 0.0, double stddev = 1.0);
  bool Bernoulli(double p);

  uint64_t seed() const { return seed_; }

 private:
  uint64_t seed_;
  uint64_t s_[4];
};

// SplitMix64 step, exposed for hashing seeds together.
uint64_t SplitMix64(uint64_t x);

}  // namespace mqa
