#include "components/perception/learned/segmenter_input.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace mqa::perception {
namespace {

TEST(SegmenterInput, NormalisesColourAndGivesHeightAboveTheFloor) {
  const int w = 10, h = 10;
  std::vector<uint8_t> rgb(w * h * 3, 255);
  std::vector<float> depth(w * h, 0.80f);
  depth[0] = 0.75f;  // 5 cm above the floor
  depth[1] = NAN;    // no return
  depth[2] = 0.0f;   // no return
  std::vector<float> out(4 * w * h);
  FillSegmenterInput(rgb.data(), depth.data(), w, h, out.data());
  EXPECT_FLOAT_EQ(out[0], 2.0f);  // (1 - 0.5) / 0.25
  const float* height = out.data() + 3 * w * h;
  EXPECT_NEAR(height[0], 1.0f, 1e-5);
  EXPECT_EQ(height[1], 0.0f);
  EXPECT_EQ(height[2], 0.0f);
  EXPECT_NEAR(height[50], 0.0f, 1e-6);
}

}  // namespace
}  // namespace mqa::perception
