#pragma once
// The random generator of every shakebox run, specified exactly so that the
// same seed gives the same packing on every platform and standard library:
// SplitMix64 (Steele, Lea & Flood 2014) seeds xoshiro256** (Blackman & Vigna
// 2018); a double in [0, 1) is the top 53 bits of a draw times 2^-53.
#include <cstdint>

namespace shakebox {

class Rng {
 public:
  explicit Rng(std::uint64_t seed);
  std::uint64_t next();
  // Uniform in [0, 1), 53 random bits.
  double uniform01();
  // Uniform in [lo, hi): lo + (hi - lo) * uniform01().
  double uniform(double lo, double hi);
  // The full state, for checkpoints.
  const std::uint64_t* state() const { return s_; }
  void setState(const std::uint64_t state[4]);

 private:
  std::uint64_t s_[4];
};

}  // namespace shakebox
