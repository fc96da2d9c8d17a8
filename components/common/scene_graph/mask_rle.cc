#include "components/common/scene_graph/mask_rle.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace mqa::graph {

std::vector<uint32_t> EncodeRle(const Mask& mask) {
  std::vector<uint32_t> runs;
  uint8_t current = 0;  // runs start with 0s
  uint32_t length = 0;
  for (uint8_t value : mask.data) {
    const uint8_t bit = value != 0 ? 1 : 0;
    if (bit != current) {
      runs.push_back(length);
      current = bit;
      length = 0;
    }
    ++length;
  }
  runs.push_back(length);
  return runs;
}

Mask DecodeRle(const std::vector<uint32_t>& runs, int width, int height) {
  if (width <= 0 || height <= 0) {
    throw std::invalid_argument("mask_runs: image size must be positive, got " +
                                std::to_string(width) + " x " + std::to_string(height));
  }
  const uint64_t total = static_cast<uint64_t>(width) * static_cast<uint64_t>(height);
  // Check the sum first so a bad message never allocates or writes past the end.
  uint64_t sum = 0;
  for (uint32_t run : runs) sum += run;
  if (sum != total) {
    throw std::invalid_argument("mask_runs: runs sum to " + std::to_string(sum) + ", expected " +
                                std::to_string(total) + " (width * height)");
  }
  Mask mask;
  mask.width = width;
  mask.height = height;
  mask.data.assign(total, 0);
  size_t at = 0;
  uint8_t value = 0;
  for (uint32_t run : runs) {
    if (value != 0) std::fill_n(mask.data.begin() + static_cast<std::ptrdiff_t>(at), run, 1);
    at += run;
    value ^= 1;
  }
  return mask;
}

}  // namespace mqa::graph
