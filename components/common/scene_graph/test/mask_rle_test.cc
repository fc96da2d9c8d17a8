// Mask run-length encoding: random masks round-trip, runs start with 0s, bad runs throw.

#include "components/common/scene_graph/mask_rle.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "components/common/random/random.h"

namespace mqa::graph {
namespace {

TEST(MaskRleTest, RandomMasksRoundTrip) {
  Rng rng(20261215);
  for (int trial = 0; trial < 200; ++trial) {
    Mask m;
    m.width = static_cast<int>(rng.UniformInt(1, 40));
    m.height = static_cast<int>(rng.UniformInt(1, 40));
    // Blobs of varying density so runs of every length occur.
    const double p = rng.Uniform();
    m.data.resize(static_cast<size_t>(m.width) * m.height);
    for (uint8_t& value : m.data) value = rng.Bernoulli(p) ? 1 : 0;
    const std::vector<uint32_t> runs = EncodeRle(m);
    uint64_t sum = 0;
    for (uint32_t r : runs) sum += r;
    EXPECT_EQ(sum, m.data.size());
    const Mask back = DecodeRle(runs, m.width, m.height);
    EXPECT_EQ(back.width, m.width);
    EXPECT_EQ(back.height, m.height);
    EXPECT_EQ(back.data, m.data) << "trial " << trial;
    EXPECT_EQ(back.Area(), m.Area());
  }
}

TEST(MaskRleTest, RunsStartWithZeros) {
  Mask m{3, 1, {1, 1, 0}};
  EXPECT_EQ(EncodeRle(m), (std::vector<uint32_t>{0, 2, 1}));
  Mask empty{2, 2, {0, 0, 0, 0}};
  EXPECT_EQ(EncodeRle(empty), (std::vector<uint32_t>{4}));
}

TEST(MaskRleTest, BadRunsThrow) {
  EXPECT_THROW(DecodeRle({1, 2}, 2, 2), std::invalid_argument);  // sum 3 != 4
  EXPECT_THROW(DecodeRle({4, 1}, 2, 2), std::invalid_argument);  // sum 5 != 4
  EXPECT_THROW(DecodeRle({0}, 0, 0), std::invalid_argument);     // no size
  EXPECT_THROW(DecodeRle({0xFFFFFFFFu, 5}, 2, 2), std::invalid_argument);
}

}  // namespace
}  // namespace mqa::graph
