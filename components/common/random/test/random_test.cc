#include "components/common/random/random.h"

#include <gtest/gtest.h>

#include <set>

namespace mqa {
namespace {

TEST(RngTest, SameSeedSameStream) {
  Rng a(42), b(42);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a.NextU64(), b.NextU64());
}

TEST(RngTest, KnownFirstValuesArePlatformIndependent) {
  // Pinned to a Python reference of SplitMix64 + xoshiro256**, so that a change of
  // algorithm (which would change every dataset) is noticed.
  Rng rng(0);
  EXPECT_EQ(rng.NextU64(), 0x1a70a846bd9cc2a9ULL);
}

TEST(RngTest, ForkIsIndependentOfDraws) {
  Rng a(7);
  Rng b(7);
  for (int i = 0; i < 10; ++i) b.NextU64();
  EXPECT_EQ(a.Fork("scene").NextU64(), b.Fork("scene").NextU64());
  EXPECT_NE(a.Fork("scene").NextU64(), a.Fork("questions").NextU64());
  EXPECT_NE(a.Fork(uint64_t{0}).NextU64(), a.Fork(uint64_t{1}).NextU64());
}

TEST(RngTest, UniformIntCoversRangeInclusive) {
  Rng rng(3);
  std::set<int64_t> seen;
  for (int i = 0; i < 1000; ++i) {
    const int64_t v = rng.UniformInt(2, 5);
    ASSERT_GE(v, 2);
    ASSERT_LE(v, 5);
    seen.insert(v);
  }
  EXPECT_EQ(seen.size(), 4u);
}

TEST(RngTest, UniformAndNormalMoments) {
  Rng rng(11);
  double sum = 0, sum_n = 0, sum_n2 = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double u = rng.Uniform(1.0, 3.0);
    ASSERT_GE(u, 1.0);
    ASSERT_LT(u, 3.0);
    sum += u;
    const double g = rng.Normal(0.0, 2.0);
    sum_n += g;
    sum_n2 += g * g;
  }
  EXPECT_NEAR(sum / n, 2.0, 0.02);
  EXPECT_NEAR(sum_n / n, 0.0, 0.05);
  EXPECT_NEAR(sum_n2 / n, 4.0, 0.15);
}

}  // namespace
}  // namespace mqa
