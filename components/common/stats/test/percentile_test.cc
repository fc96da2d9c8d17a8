#include "components/common/stats/percentile.h"

#include <gtest/gtest.h>

namespace mqa::stats {
namespace {

TEST(PercentileTest, InterpolatesBetweenRanks) {
  const std::vector<double> v = {4, 1, 3, 2};  // sorted 1 2 3 4
  EXPECT_DOUBLE_EQ(Percentile(v, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(Percentile(v, 1.0), 4.0);
  EXPECT_DOUBLE_EQ(Median(v), 2.5);
  EXPECT_DOUBLE_EQ(Percentile(v, 0.9), 3.7);
  EXPECT_DOUBLE_EQ(Median({5, 1, 9}), 5.0);
}

TEST(PercentileTest, EmptyIsZeroAndQIsClamped) {
  EXPECT_EQ(Percentile({}, 0.5), 0.0);
  EXPECT_DOUBLE_EQ(Percentile({1, 2}, -1.0), 1.0);
  EXPECT_DOUBLE_EQ(Percentile({1, 2}, 2.0), 2.0);
}

}  // namespace
}  // namespace mqa::stats
