#include <vistask/core/random.hpp>

#include <cstdint>
#include <random>
#include <set>

#include <gtest/gtest.h>

using vistask::derive_seed;
using vistask::FastRng;
using vistask::Rng;
using vistask::Rng64;
using vistask::SplitMix64;

// The streams must draw what the standard distributions draw on the bare engines: the
// seeded sequences behind the published figures were drawn that way.
TEST(Rng, NormalDrawsAreThoseOfStdNormalDistributionOnMt19937) {
  for (const unsigned seed : {1u, 3u, 77u, 20261214u}) {
    Rng rng(seed);
    std::mt19937 engine(seed);
    std::normal_distribution<double> normal(0.0, 1.0);
    for (int k = 0; k < 1001; ++k) ASSERT_EQ(rng.normal(), normal(engine)) << seed << " " << k;
  }
}

TEST(Rng, ScaledNormalDrawsAreThoseOfStdNormalDistribution) {
  Rng rng(5);
  std::mt19937 engine(5);
  std::normal_distribution<double> normal(0.25, 1.5);
  for (int k = 0; k < 1000; ++k) ASSERT_EQ(rng.normal(0.25, 1.5), normal(engine)) << k;
}

TEST(Rng, UniformDrawsAreThoseOfTheStdDistributions) {
  Rng rng(9);
  std::mt19937 engine(9);
  for (int k = 0; k < 1000; ++k) {
    ASSERT_EQ(rng.uniform(-0.3, 0.3), std::uniform_real_distribution<double>(-0.3, 0.3)(engine));
    ASSERT_EQ(rng.uniform(0.2f, 0.8f), std::uniform_real_distribution<float>(0.2f, 0.8f)(engine));
    ASSERT_EQ(rng.uniform_int(2, 7), std::uniform_int_distribution<int>(2, 7)(engine));
    ASSERT_EQ(rng(), engine());
  }
}

TEST(Rng64, DrawsAreThoseOfMt19937_64) {
  const std::uint64_t seed = 0x123456789abcdefULL;
  Rng64 rng(seed);
  std::mt19937_64 engine(seed);
  for (int k = 0; k < 1000; ++k) {
    ASSERT_EQ(rng.uniform(1.0, 2.0), std::uniform_real_distribution<double>(1.0, 2.0)(engine));
    ASSERT_EQ(rng.uniform_int(0, 2), std::uniform_int_distribution<int>(0, 2)(engine));
  }
}

TEST(SplitMix64, MatchesTheReferenceImplementation) {
  // The first outputs of the authors' C code from state 0.
  SplitMix64 g(0);
  EXPECT_EQ(g(), 0xe220a8397b1dcdafULL);
  EXPECT_EQ(g(), 0x6e789e6aa1b965f4ULL);
  EXPECT_EQ(g(), 0x06c45d188009454fULL);
}

TEST(FastRng, BelowIsTheMultiplyShiftOfTheHighWord) {
  FastRng rng(42);
  SplitMix64 g(42);
  for (const std::uint32_t n : {1u, 2u, 3u, 1000u, 307200u, 0xffffffffu}) {
    for (int k = 0; k < 200; ++k) {
      const std::uint32_t expected = static_cast<std::uint32_t>(((g() >> 32) * n) >> 32);
      const std::uint32_t i = rng.below(n);
      ASSERT_EQ(i, expected);
      ASSERT_LT(i, n);
    }
  }
  Rng small(1);
  for (int k = 0; k < 1000; ++k) ASSERT_LT(small.below(10), 10u);
}

TEST(DeriveSeed, IsTwoSplitMix64Outputs) {
  // The formula the RGB-D sensor's frame streams have always used.
  for (const std::uint64_t seed : {0ULL, 1ULL, 7ULL, 0xdeadbeefULL}) {
    for (std::uint64_t index = 0; index < 50; ++index) {
      SplitMix64 first(seed);
      SplitMix64 second(first() ^ (index * 0xd1b54a32d192ed03ULL));
      ASSERT_EQ(derive_seed(seed, index), second());
    }
  }
}

TEST(Substream, DependsOnSeedAndIndexOnly) {
  Rng a(11), b(11);
  for (int k = 0; k < 37; ++k) a.normal();  // a has drawn, b has not
  for (std::uint64_t index = 0; index < 5; ++index) {
    Rng sa = a.substream(index), sb = b.substream(index);
    EXPECT_EQ(sa.seed(), derive_seed(11, index));
    for (int k = 0; k < 20; ++k) ASSERT_EQ(sa(), sb());
  }
}

TEST(Substream, DistinctIndicesGiveDistinctStreams) {
  const Rng root(3);
  std::set<std::uint64_t> seeds;
  std::set<std::uint32_t> first_draws;
  for (std::uint64_t index = 0; index < 1000; ++index) {
    Rng s = root.substream(index);
    seeds.insert(s.seed());
    first_draws.insert(static_cast<std::uint32_t>(s()));
  }
  EXPECT_EQ(seeds.size(), 1000u);
  EXPECT_GT(first_draws.size(), 995u);
}

TEST(RandomStream, IsAUniformRandomBitGenerator) {
  Rng rng(2);
  std::mt19937 engine(2);
  std::uniform_int_distribution<int> d(0, 99);
  for (int k = 0; k < 100; ++k) ASSERT_EQ(d(rng), d(engine));
}
