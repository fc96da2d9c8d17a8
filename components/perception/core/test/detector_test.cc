// The Detector base: frame validation before any backend runs.
#include "components/perception/core/detector.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace mqa::perception {
namespace {

using ::testing::HasSubstr;

RgbdFrame Frame(int w = 224, int h = 224) {
  RgbdFrame f;
  f.episode_id = "ep";
  f.step = 3;
  f.color_width = w;
  f.color_height = h;
  f.rgb.assign(static_cast<size_t>(w) * h * 3, 100);
  f.depth.width = w;
  f.depth.height = h;
  f.depth.data.assign(static_cast<size_t>(w) * h, 0.9f);
  return f;
}

// A backend that counts its calls and detects nothing.
class CountingDetector : public Detector {
 public:
  std::string_view backend() const override { return "counting"; }
  ImageSize input_size() const override { return {224, 224}; }
  int calls = 0;

 protected:
  graph::FrameDetections DoDetect(const RgbdFrame& frame, const SimTruth*) override {
    ++calls;
    graph::FrameDetections d;
    d.episode_id = frame.episode_id;
    d.step = frame.step;
    return d;
  }
};

std::string ErrorOf(const RgbdFrame& frame) {
  try {
    ValidateFrame(frame, {224, 224});
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(DetectorTest, GoodFrameReachesTheBackend) {
  CountingDetector d;
  RgbdFrame f = Frame();
  f.depth.data[5] = std::numeric_limits<float>::quiet_NaN();  // no hit: allowed
  EXPECT_EQ(d.Detect(f).step, 3);
  EXPECT_EQ(d.calls, 1);
}

TEST(DetectorTest, WrongSizeNamesBothSizes) {
  EXPECT_THAT(ErrorOf(Frame(640, 480)),
              HasSubstr("frame.color: size 640x480 is not supported; this detector takes 224x224"));
  CountingDetector d;
  EXPECT_THROW(d.Detect(Frame(100, 100)), std::invalid_argument);
  EXPECT_EQ(d.calls, 0);
}

TEST(DetectorTest, WrongEncodingsAreNamed) {
  RgbdFrame f = Frame();
  f.color_encoding = "bgr8";
  EXPECT_THAT(ErrorOf(f), HasSubstr("frame.color.encoding: expected rgb8, got 'bgr8'"));
  f = Frame();
  f.depth_encoding = "16UC1";
  EXPECT_THAT(ErrorOf(f), HasSubstr("frame.depth.encoding: expected 32FC1 (metres), got '16UC1'"));
}

TEST(DetectorTest, EmptyFrameIsRefused) {
  EXPECT_THAT(ErrorOf(RgbdFrame{}), HasSubstr("frame.color: empty frame (0x0)"));
  RgbdFrame f = Frame();
  f.depth.data.assign(f.depth.data.size(), std::numeric_limits<float>::quiet_NaN());
  EXPECT_THAT(ErrorOf(f), HasSubstr("frame.depth: empty frame (no pixel hit anything)"));
}

TEST(DetectorTest, InconsistentBuffersAreRefused) {
  RgbdFrame f = Frame();
  f.rgb.resize(10);
  EXPECT_THAT(ErrorOf(f), HasSubstr("frame.color: 10 bytes, expected 150528"));
  f = Frame();
  f.depth.width = 200;
  EXPECT_THAT(ErrorOf(f), HasSubstr("frame.depth: size 200x224 differs"));
  f = Frame();
  f.depth.data.pop_back();
  EXPECT_THAT(ErrorOf(f), HasSubstr("frame.depth: 50175 values, expected 50176"));
}

TEST(DetectorTest, InfAndNonPositiveDepthAreRefusedWithThePixel) {
  RgbdFrame f = Frame();
  f.depth.data[2 * 224 + 7] = std::numeric_limits<float>::infinity();
  EXPECT_THAT(ErrorOf(f), HasSubstr("frame.depth: inf at pixel (7, 2)"));
  f = Frame();
  f.depth.data[224 + 1] = -0.5f;
  EXPECT_THAT(ErrorOf(f), HasSubstr("non-positive depth -0.5"));
  EXPECT_THAT(ErrorOf(f), HasSubstr("at pixel (1, 1)"));
}

}  // namespace
}  // namespace mqa::perception
