#include "simulation/dataset/toy_world.h"

#include <gtest/gtest.h>

namespace mqa::dataset {
namespace {

TEST(ToyWorldTest, DeterministicScenesAndTruth) {
  ToyWorld a({"pen", "key"}), b({"pen", "key"});
  a.Reset(42, Difficulty::kHard);
  b.Reset(42, Difficulty::kHard);
  const auto oa = a.Observe(), ob = b.Observe();
  ASSERT_EQ(oa.truth.objects.size(), ob.truth.objects.size());
  EXPECT_GE(oa.truth.objects.size(), 10u);
  for (size_t i = 0; i < oa.truth.objects.size(); ++i) {
    EXPECT_EQ(oa.truth.objects[i].visible_pixels, ob.truth.objects[i].visible_pixels);
    EXPECT_LE(oa.truth.objects[i].visible_fraction, 1.0);
  }
  EXPECT_EQ(cv::countNonZero(a.LastFrame().ids != b.LastFrame().ids), 0);
}

TEST(ToyWorldTest, OcclusionAndPush) {
  ToyWorld w({"key", "notebook"});
  ToyObject key, book;
  key.id = 1, key.category = "key", key.u = 100, key.v = 100, key.hu = 8, key.hv = 4;
  book.id = 2, book.category = "notebook", book.u = 100, book.v = 100, book.hu = 20, book.hv = 15,
  book.layer = 1;
  w.SetObjects({key, book});
  auto obs = w.Observe();
  EXPECT_EQ(obs.truth.objects[0].visible_fraction, 0.0);
  EXPECT_EQ(obs.truth.objects[0].occluders, std::vector<int>{2});
  ASSERT_FALSE(obs.truth.relations.empty());
  // Push the notebook along +u from its left edge: cell x = (100 - 20 - 6 - 4) / 8.
  const oracle::PushResult r = w.Push({9, 12, 0, false});
  EXPECT_TRUE(r.accepted);
  obs = w.Observe();
  EXPECT_GT(obs.truth.objects[0].visible_fraction, 0.0);
  EXPECT_FALSE(w.Push({0, 0, 0, false}).accepted);  // outside the bin
  w.RestoreState();
}

}  // namespace
}  // namespace mqa::dataset
