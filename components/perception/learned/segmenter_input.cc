#include "components/perception/learned/segmenter_input.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace mqa::perception {

void FillSegmenterInput(const uint8_t* rgb, const float* depth, int w, int h, float* out) {
  const size_t n = static_cast<size_t>(w) * h;
  for (size_t i = 0; i < n; ++i) {
    for (int c = 0; c < 3; ++c) {
      out[c * n + i] = (static_cast<float>(rgb[3 * i + c]) / 255.0f - 0.5f) / 0.25f;
    }
  }
  // The floor: the 90th percentile of the valid depths (objects are nearer).
  std::vector<float> valid;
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
}

}  // namespace mqa::perception
