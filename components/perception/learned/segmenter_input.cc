#include "components/perception/learned/segmenter_input.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "components/common/demand.h"

namespace mqa::perception {

void FillSegmenterInput(const uint8_t* rgb, const float* depth, int w, int h, int channels,
                        float* out) {
  SegmenterInputScratch scratch;
  FillSegmenterInput(rgb, depth, w, h, channels, out, scratch);
}

void FillSegmenterInput(const uint8_t* rgb, const float* depth, int w, int h, int channels,
                        float* out, SegmenterInputScratch& scratch) {
  MQA_DEMAND(channels == kSegmenterInputChannels || channels == kSegmenterReliefInputChannels);
  const size_t n = static_cast<size_t>(w) * h;
  for (size_t i = 0; i < n; ++i) {
    for (int c = 0; c < 3; ++c) {
      out[c * n + i] = (static_cast<float>(rgb[3 * i + c]) / 255.0f - 0.5f) / 0.25f;
    }
  }
  // The floor: the 90th percentile of the valid depths (objects are nearer).
  std::vector<float>& valid = scratch.depths;
  valid.clear();
  valid.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    if (std::isfinite(depth[i]) && depth[i] > 0) valid.push_back(depth[i]);
  }
  float floor = 0;
  if (!valid.empty()) {
    const size_t k = (valid.size() * 9) / 10;
    std::nth_element(valid.begin(), valid.begin() + static_cast<std::ptrdiff_t>(k), valid.end());
    floor = valid[k];
  }
  float* height = out + 3 * n;
  for (size_t i = 0; i < n; ++i) {
    const float d = depth[i];
    height[i] = (std::isfinite(d) && d > 0) ? std::clamp((floor - d) / 0.05f, -2.0f, 6.0f) : 0.0f;
  }
  if (channels == kSegmenterInputChannels) return;

  // The local relief: the height (in metres, as channel 3 before its scale) minus its mean
  // over the window, clipped at the image border, from a summed-area table.
  const int stride = w + 1;
  std::vector<double>& sat = scratch.sums;
  sat.assign(static_cast<size_t>(stride) * (h + 1), 0.0);
  for (int v = 0; v < h; ++v) {
    double row = 0;
    for (int u = 0; u < w; ++u) {
      row += 0.05 * height[static_cast<size_t>(v) * w + u];
      sat[static_cast<size_t>(v + 1) * stride + u + 1] =
          sat[static_cast<size_t>(v) * stride + u + 1] + row;
    }
  }
  float* relief = out + 4 * n;
  const int r = kReliefRadiusPx;
  for (int v = 0; v < h; ++v) {
    const int v0 = std::max(0, v - r), v1 = std::min(h, v + r + 1);
    for (int u = 0; u < w; ++u) {
      const int u0 = std::max(0, u - r), u1 = std::min(w, u + r + 1);
      const double sum =
          sat[static_cast<size_t>(v1) * stride + u1] - sat[static_cast<size_t>(v0) * stride + u1] -
          sat[static_cast<size_t>(v1) * stride + u0] + sat[static_cast<size_t>(v0) * stride + u0];
      const double mean = sum / ((v1 - v0) * (u1 - u0));
      const size_t i = static_cast<size_t>(v) * w + u;
      const double x = (0.05 * height[i] - mean) / kReliefScaleM;
      relief[i] = static_cast<float>(std::clamp(x, -double{kReliefClamp}, double{kReliefClamp}));
    }
  }
}

}  // namespace mqa::perception
