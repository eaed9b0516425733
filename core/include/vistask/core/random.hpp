#pragma once
//! \file random.hpp
//! Seeded random streams, the only source of randomness in vistask (no global state, no
//! clock): a value constructed from a seed gives the same draws on every run.
//!
//! `RandomStream<Engine>` wraps a standard engine with the draws the library needs. Three
//! engines are in use, each for a reason:
//! - `Rng` (std::mt19937), the default: pixel noise, rendered image noise and textures,
//!   calibration viewpoints, the examples' random starts;
//! - `Rng64` (std::mt19937_64): the random tabletop scenes;
//! - `FastRng` (SplitMix64, below): the per-pixel paths (depth noise of the RGB-D sensor,
//!   the fast tabletop path's plane hypotheses), where one 64-bit word per draw counts.
//!
//! Independent sub-streams: `stream.substream(k)` is a new stream of the same engine seeded
//! with `derive_seed(stream.seed(), k)`, a SplitMix64 hash of (seed, k). Use one sub-stream
//! per independent consumer (per frame, per trial, per camera) rather than offsetting seeds
//! by hand, so that adding draws to one consumer leaves the others' sequences unchanged.
//!
//! Draws are those of libstdc++'s distributions on the engine (`normal()` is
//! std::normal_distribution<double>, which caches the second variate of each pair; the
//! cache lives in the stream, so a stream's normal draws form one sequence whatever the
//! mean and deviation asked each time).

#include <cstdint>
#include <random>

namespace vistask {

//! SplitMix64 (Steele, Lea, Flood, "Fast splittable pseudorandom number generators",
//! OOPSLA 2014) as a standard engine (UniformRandomBitGenerator): one 64-bit output per
//! call; the state is the seed itself.
class SplitMix64 {
 public:
  using result_type = std::uint64_t;

  //! The engine whose state is `state`.
  explicit constexpr SplitMix64(std::uint64_t state = 0) : state_(state) {}
  //! Resets the state.
  constexpr void seed(std::uint64_t state) { state_ = state; }

  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return ~result_type{0}; }

  //! The next output; advances the state by the golden-ratio increment.
  constexpr result_type operator()() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }

 private:
  std::uint64_t state_;
};

//! The seed of sub-stream `index` of a stream seeded with `seed`: two SplitMix64 outputs,
//! the first of the seed, mixed with the index by an odd constant, then hashed again. Distinct
//! indices give unrelated seeds; the function is fixed (the depth noise of frame n of an
//! RgbdSensor is derive_seed(seed, n)).
constexpr std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t index) {
  SplitMix64 first(seed);
  SplitMix64 second(first() ^ (index * 0xd1b54a32d192ed03ULL));
  return second();
}

//! A seeded random stream on a standard engine (std::mt19937, std::mt19937_64 or
//! SplitMix64). Also a UniformRandomBitGenerator itself, so std::shuffle and the std
//! distributions accept it.
template <class Engine>
class RandomStream {
 public:
  using engine_type = Engine;
  using result_type = typename Engine::result_type;

  //! The stream of `seed` (the engine is constructed from it; std::mt19937 keeps its low
  //! 32 bits).
  explicit RandomStream(std::uint64_t seed = 1)
      : engine_(static_cast<result_type>(seed)), seed_(seed) {}

  //! The seed this stream was constructed from.
  std::uint64_t seed() const { return seed_; }
  //! An independent stream of the same engine: seeded with derive_seed(seed(), index). It
  //! does not depend on how much this stream has drawn.
  RandomStream substream(std::uint64_t index) const {
    return RandomStream(derive_seed(seed_, index));
  }

  static constexpr result_type min() { return Engine::min(); }
  static constexpr result_type max() { return Engine::max(); }
  //! Raw engine output, for table-driven draws on hot paths.
  result_type operator()() { return engine_(); }

  //! A standard normal draw, N(0, 1).
  double normal() { return normal_(engine_); }
  //! A draw from N(mean, stddev^2) (libstdc++'s formula: normal() * stddev + mean).
  double normal(double mean, double stddev) { return normal() * stddev + mean; }
  //! A uniform draw in [lo, hi) (std::uniform_real_distribution<double>).
  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(engine_);
  }
  //! A uniform draw in [lo, hi) in single precision (std::uniform_real_distribution<float>).
  float uniform(float lo, float hi) {
    return std::uniform_real_distribution<float>(lo, hi)(engine_);
  }
  //! A uniform integer in [lo, hi], both included (std::uniform_int_distribution<int>).
  int uniform_int(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(engine_); }
  //! A fast index in [0, n) from the high 32 bits of one output, by multiply-shift (Lemire
  //! 2019, without the rejection step: the bias is below n / 2^32).
  std::uint32_t below(std::uint32_t n) {
    std::uint64_t high = engine_();
    if constexpr (Engine::max() > 0xffffffffULL) high >>= 32;
    return static_cast<std::uint32_t>(((high & 0xffffffffULL) * n) >> 32);
  }

  //! The engine, for std distributions the stream does not wrap.
  Engine& engine() { return engine_; }

 private:
  Engine engine_;
  std::uint64_t seed_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

//! The library's default stream.
using Rng = RandomStream<std::mt19937>;
//! The stream of the random tabletop scenes.
using Rng64 = RandomStream<std::mt19937_64>;
//! The stream of the per-pixel paths.
using FastRng = RandomStream<SplitMix64>;

}  // namespace vistask
