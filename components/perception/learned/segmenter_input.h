#pragma once
// The segmenter's input encoding, shared by training and inference (pure C++).
// Four channels, CHW float: R, G, B as (x / 255 - 0.5) / 0.25, and the height
// above the bin floor, (floor - depth) / 0.05 m clamped to [-2, 6], where floor =
// the 90th percentile of the frame's valid depths and a pixel with no return
// (depth NaN or <= 0) has height 0.

#include <cstdint>

namespace mqa::perception {

inline constexpr int kSegmenterInputChannels = 4;

// rgb: w * h * 3 bytes (rgb8), depth: w * h metres; out: 4 * w * h floats.
void FillSegmenterInput(const uint8_t* rgb, const float* depth, int w, int h, float* out);

}  // namespace mqa::perception
