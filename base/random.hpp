// The project PRNG: xoshiro256** seeded through SplitMix64, with hysim's own uniform and normal
// mappings, so one seed gives the same bits with any standard library (std distributions differ).
#pragma once

#include <cstdint>
#include <string_view>

namespace hysim::base {

//! One step of SplitMix64 (Steele, Lea, Flood 2014); advances state.
std::uint64_t splitmix64(std::uint64_t& state);

//! Derives an independent 64-bit seed for a named sub-stream ("organ", "pathology/2", ...), so
//! that adding a draw in one part of a session never shifts the numbers of another.
std::uint64_t derive_seed(std::uint64_t seed, std::string_view stream);

class Rng {
 public:
  explicit Rng(std::uint64_t seed);
  //! Raw 64 random bits (xoshiro256**, Blackman & Vigna 2018).
  std::uint64_t next();
  //! Uniform in [0, 1) with 53 random bits.
  double uniform01();
  //! Uniform in [lo, hi).
  double uniform(double lo, double hi);
  //! Uniform in [-1, 1], the paper's x in d(p) = a0 r(p) x.
  double symmetric();
  //! Uniform integer in [0, n), unbiased (rejection); n > 0.
  std::uint64_t below(std::uint64_t n);
  //! Standard normal (Marsaglia polar method; uses only sqrt and log).
  double normal();
  //! A new generator for a named sub-stream of this one's seed.
  Rng stream(std::string_view name) const;

  std::uint64_t seed() const { return seed_; }

 private:
  std::uint64_t seed_;
  std::uint64_t s_[4];
};

}  // namespace hysim::base
