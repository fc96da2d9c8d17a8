#pragma once
// The segmenter's input encoding, shared by training and inference (pure C++).
// CHW float channels:
//   0-2  R, G, B as (x / 255 - 0.5) / 0.25;
//   3    the height above the bin floor, (floor - depth) / 0.05 m clamped to [-2, 6], where
//        floor = the 90th percentile of the frame's valid depths and a pixel with no return
//        (depth NaN or <= 0) has height 0;
//   4    (models with 5 input channels) the local relief: the height minus its mean over the
//        (2 kReliefRadiusPx + 1)^2 window around the pixel, / kReliefScaleM, clamped to
//        [-kReliefClamp, kReliefClamp]. A 3 mm key on a book is 0.06 in channel 3, lost
//        beside the 3 cm step of the book's own edge; here a 4 x 4 px key is about 1.2 and a
//        long 4 px shank about 0.8 (a high-pass: flat inside anything wider than the window).
//        A pixel with no return counts as floor (height 0), so holes beside an object show
//        as relief: simulated depth has none; a real sensor's would want filling first.

#include <cstdint>
#include <vector>

namespace mqa::perception {

inline constexpr int kSegmenterInputChannels = 4;  // the default
inline constexpr int kSegmenterReliefInputChannels = 5;
inline constexpr int kReliefRadiusPx = 4;
inline constexpr float kReliefScaleM = 0.002f;
inline constexpr float kReliefClamp = 4.0f;

// Working space of FillSegmenterInput, kept by a caller that encodes frame after frame: once
// it has grown to the frame size, encoding allocates nothing.
struct SegmenterInputScratch {
  std::vector<float> depths;  // the valid depths (for the floor's percentile)
  std::vector<double> sums;   // the relief's summed-area table, (w + 1) x (h + 1)
};

// rgb: w * h * 3 bytes (rgb8), depth: w * h metres; out: channels * w * h floats.
// `channels` is kSegmenterInputChannels or kSegmenterReliefInputChannels (DEMANDed).
void FillSegmenterInput(const uint8_t* rgb, const float* depth, int w, int h, int channels,
                        float* out, SegmenterInputScratch& scratch);
// The same with a scratch of its own (one-off encodings: training's samples, tests).
void FillSegmenterInput(const uint8_t* rgb, const float* depth, int w, int h, int channels,
                        float* out);

}  // namespace mqa::perception
