#include "components/perception/core/instance_matching.h"

#include <gtest/gtest.h>

namespace mqa::perception {
namespace {

graph::Mask Rect(int w, int h, int u0, int v0, int u1, int v1) {
  graph::Mask m{w, h, std::vector<uint8_t>(static_cast<size_t>(w) * h, 0)};
  for (int v = v0; v < v1; ++v)
    for (int u = u0; u < u1; ++u) m.data[v * w + u] = 1;
  return m;
}

TEST(InstanceMatching, MatchesByIouOneToOne) {
  const int w = 20, h = 10;
  std::vector<uint16_t> ids(w * h, 0);
  for (int v = 0; v < 10; ++v)
    for (int u = 0; u < 10; ++u) ids[v * w + u] = 7;  // 100 px
  for (int v = 0; v < 10; ++v)
    for (int u = 10; u < 20; ++u) ids[v * w + u] = 9;  // 100 px
  const graph::Mask good = Rect(w, h, 0, 0, 9, 10);    // IoU 0.9 with 7
  const graph::Mask dup = Rect(w, h, 0, 0, 6, 10);     // IoU 0.6 with 7, but 7 is taken
  const graph::Mask half = Rect(w, h, 10, 0, 14, 10);  // IoU 0.4 with 9: no match
  const InstanceMatch m = MatchInstances({&good, &dup, &half}, ids.data(), w, h, {7, 9, 11});
  EXPECT_EQ(m.truth_of_detection, (std::vector<int>{0, -1, -1}));
  EXPECT_EQ(m.detection_of_truth, (std::vector<int>{0, -1, -1}));
  EXPECT_NEAR(m.iou_of_detection[0], 0.9, 1e-9);
  EXPECT_EQ(m.truth_area, (std::vector<int>{100, 100, 0}));
}

TEST(InstanceMatching, RefusesAMaskOfAnotherSize) {
  std::vector<uint16_t> ids(16, 0);
  const graph::Mask other = Rect(5, 5, 0, 0, 1, 1);
  EXPECT_THROW(MatchInstances({&other}, ids.data(), 4, 4, {1}), std::invalid_argument);
}

}  // namespace
}  // namespace mqa::perception
