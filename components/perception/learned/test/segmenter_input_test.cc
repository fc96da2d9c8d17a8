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
  FillSegmenterInput(rgb.data(), depth.data(), w, h, kSegmenterInputChannels, out.data());
  EXPECT_FLOAT_EQ(out[0], 2.0f);  // (1 - 0.5) / 0.25
  const float* height = out.data() + 3 * w * h;
  EXPECT_NEAR(height[0], 1.0f, 1e-5);
  EXPECT_EQ(height[1], 0.0f);
  EXPECT_EQ(height[2], 0.0f);
  EXPECT_NEAR(height[50], 0.0f, 1e-6);
}

// A 3 mm key on a 3 cm book: in the height channel the key is 0.06 above the book; in the
// relief channel it stands out (about 1.2 at its middle) while the book's interior, far from
// its edges and the key, is flat (0) and the floor beside the book dips below 0.
TEST(SegmenterInput, TheReliefChannelRaisesAThinObjectOnALargerOne) {
  const int w = 60, h = 40;
  std::vector<uint8_t> rgb(w * h * 3, 128);
  std::vector<float> depth(w * h, 0.80f);
  const auto at = [&](int u, int v) { return static_cast<size_t>(v) * w + u; };
  for (int v = 0; v < h; ++v) {
    for (int u = 20; u < w; ++u) depth[at(u, v)] = 0.77f;  // the book, 3 cm
  }
  for (int v = 18; v < 22; ++v) {
    for (int u = 40; u < 44; ++u) depth[at(u, v)] = 0.767f;  // the key, 3 mm on it
  }
  std::vector<float> four(4 * w * h), five(5 * w * h, -99.0f);
  FillSegmenterInput(rgb.data(), depth.data(), w, h, kSegmenterInputChannels, four.data());
  FillSegmenterInput(rgb.data(), depth.data(), w, h, kSegmenterReliefInputChannels, five.data());
  const size_t n = static_cast<size_t>(w) * h;
  // The first four channels do not depend on the fifth.
  for (size_t i = 0; i < 4 * n; ++i) ASSERT_EQ(four[i], five[i]) << i;
  const float* height = five.data() + 3 * n;
  const float* relief = five.data() + 4 * n;
  EXPECT_NEAR(height[at(41, 19)] - height[at(30, 5)], 0.06f, 1e-4);
  // Mean over the 9 x 9 window at the key's middle: 16 of 81 pixels are the key.
  EXPECT_NEAR(relief[at(41, 19)], 0.003 * (1 - 16.0 / 81) / kReliefScaleM, 1e-3);
  EXPECT_NEAR(relief[at(30, 5)], 0.0f, 1e-4);  // the book's interior
  EXPECT_NEAR(relief[at(5, 5)], 0.0f, 1e-4);   // the floor, far from the book
  EXPECT_LT(relief[at(18, 5)], -1.0f);         // the floor beside the book's edge
  EXPECT_EQ(relief[at(21, 5)], kReliefClamp);  // the book's edge, clamped
}

// A kept scratch serves frames of any size and content: each encoding is the one a fresh
// scratch gives (nothing of the previous frame leaks into the floor or the relief).
TEST(SegmenterInput, AReusedScratchEncodesEachFrameAsAFreshOne) {
  SegmenterInputScratch scratch;
  const int sizes[][2] = {{30, 20}, {12, 9}, {30, 20}};
  for (int k = 0; k < 3; ++k) {
    const int w = sizes[k][0], h = sizes[k][1];
    const size_t n = static_cast<size_t>(w) * h;
    std::vector<uint8_t> rgb(3 * n);
    std::vector<float> depth(n);
    for (size_t i = 0; i < n; ++i) {
      rgb[3 * i] = static_cast<uint8_t>((i * 37 + k) % 256);
      depth[i] = 0.8f - 0.01f * static_cast<float>((i * 13 + 5 * k) % 7);
    }
    depth[k] = NAN;
    std::vector<float> fresh(5 * n), reused(5 * n);
    FillSegmenterInput(rgb.data(), depth.data(), w, h, kSegmenterReliefInputChannels, fresh.data());
    FillSegmenterInput(rgb.data(), depth.data(), w, h, kSegmenterReliefInputChannels, reused.data(),
                       scratch);
    ASSERT_EQ(fresh, reused) << "frame " << k;
  }
}

}  // namespace
}  // namespace mqa::perception
