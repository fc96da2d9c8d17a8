// Grouping of centre / offset / semantic maps into instances, on synthetic maps.
#include "components/perception/core/instance_grouping.h"

#include <gtest/gtest.h>

#include <cmath>

namespace mqa::perception {
namespace {

// Two touching squares of different classes, side by side, with ideal maps:
// offsets point at each square's centre, a heatmap peak at each centre.
SegmenterMaps TwoSquares(int cls_a, int cls_b) {
  SegmenterMaps m;
  m.width = 32;
  m.height = 16;
  m.stride = 2;
  const size_t n = 32 * 16, hn = 16 * 8;
  m.semantic.assign(n, 0);
  m.semantic_score.assign(n, 0.9f);
  m.centre.assign(hn, 0.0f);
  m.offset_u.assign(hn, 0.0f);
  m.offset_v.assign(hn, 0.0f);
  m.visible.assign(hn, 0.0f);
  // Square A: u 4..11, v 4..11 (centre 7.5, 7.5); square B: u 12..19 (centre 15.5, 7.5).
  for (int v = 4; v < 12; ++v) {
    for (int u = 4; u < 20; ++u) m.semantic[v * 32 + u] = u < 12 ? cls_a : cls_b;
  }
  for (int hv = 0; hv < 8; ++hv) {
    for (int hu = 0; hu < 16; ++hu) {
      const int u = hu * 2, v = hv * 2;
      const bool in_a = u >= 4 && u < 12, in_b = u >= 12 && u < 20;
      if (v < 4 || v >= 12 || !(in_a || in_b)) continue;
      const double cu = in_a ? 7.5 : 15.5, cv = 7.5;
      m.offset_u[hv * 16 + hu] = static_cast<float>(cu - u);
      m.offset_v[hv * 16 + hu] = static_cast<float>(cv - v);
      m.visible[hv * 16 + hu] = in_a ? 0.8f : 0.3f;
    }
  }
  // Peaks at head cells (3, 3) and (7, 3): full-res centres 7.5 and 15.5... (cell centre
  // (hu + 0.5) * 2 - 0.5 = 6.5 and 14.5, within a pixel).
  m.centre[3 * 16 + 3] = 0.95f;
  m.centre[3 * 16 + 2] = 0.5f;  // a shoulder, not a peak
  m.centre[3 * 16 + 7] = 0.9f;
  return m;
}

TEST(InstanceGrouping, SplitsTouchingObjectsByTheirCentres) {
  const std::vector<GroupedInstance> out = GroupInstances(TwoSquares(1, 2));
  ASSERT_EQ(out.size(), 2u);
  // Strongest first: A (peak 0.95) then B.
  EXPECT_EQ(out[0].category_index, 0);
  EXPECT_EQ(out[1].category_index, 1);
  EXPECT_EQ(out[0].mask.Area(), 64);
  EXPECT_EQ(out[1].mask.Area(), 64);
  EXPECT_EQ(out[0].bbox, (graph::BoxPx{4, 4, 8, 8}));
  EXPECT_EQ(out[1].bbox, (graph::BoxPx{12, 4, 8, 8}));
  EXPECT_NEAR(out[0].visible_fraction, 0.8, 1e-6);
  EXPECT_NEAR(out[1].visible_fraction, 0.3, 1e-6);
  EXPECT_NEAR(out[0].score, 0.95 * 0.9, 1e-6);
}

// A pen on a book: the heatmap found both centres, but every pixel's offset points at the
// book's. The plain vote gives the book all of it; the class-aware vote gives the pen the pixels
// the semantics call pen, when the pen's centre is within the slack of the book's.
TEST(InstanceGrouping, TheClassAwareVoteKeepsASmallObjectsPixels) {
  SegmenterMaps m = TwoSquares(1, 2);
  for (int hv = 0; hv < 8; ++hv) {
    for (int hu = 0; hu < 16; ++hu) {
      const int u = hu * 2, v = hv * 2;
      if (v < 4 || v >= 12 || u < 4 || u >= 20) continue;
      m.offset_u[hv * 16 + hu] = static_cast<float>(7.5 - u);
      m.offset_v[hv * 16 + hu] = static_cast<float>(7.5 - v);
    }
  }
  GroupingOptions o;
  o.min_area_px = 10;
  const std::vector<GroupedInstance> plain = GroupInstances(m, o);
  ASSERT_EQ(plain.size(), 1u);
  EXPECT_EQ(plain[0].mask.Area(), 128);
  EXPECT_EQ(plain[0].category_index, 0);  // a tie of 64 and 64: the first class

  o.class_vote_slack_px = 10;  // the pen's centre is 8 px from the book's
  const std::vector<GroupedInstance> aware = GroupInstances(m, o);
  ASSERT_EQ(aware.size(), 2u);
  EXPECT_EQ(aware[0].category_index, 0);
  EXPECT_EQ(aware[0].mask.Area(), 64);
  EXPECT_EQ(aware[1].category_index, 1);
  EXPECT_EQ(aware[1].mask.Area(), 64);
  EXPECT_EQ(aware[1].bbox, (graph::BoxPx{12, 4, 8, 8}));

  // A slack smaller than how much farther the pen's centre is than the book's: the plain vote.
  o.class_vote_slack_px = 1;
  EXPECT_EQ(GroupInstances(m, o).size(), 1u);
  // With the offsets of TwoSquares (each square's own centre) the class-aware vote changes
  // nothing.
  o.class_vote_slack_px = 10;
  const std::vector<GroupedInstance> ideal = GroupInstances(TwoSquares(1, 2), o);
  const std::vector<GroupedInstance> ideal_plain = GroupInstances(TwoSquares(1, 2));
  ASSERT_EQ(ideal.size(), ideal_plain.size());
  for (size_t k = 0; k < ideal.size(); ++k) EXPECT_EQ(ideal[k].mask.data, ideal_plain[k].mask.data);
}

// A pen (class 2, v 9..10, u 6..15: 20 px) on a book (class 1, u 2..21, v 2..13), at full
// resolution: one centre peak, the book's at (11, 5), and every pixel's offset pointing at it.
// The heatmap has only a weak bump (0.05, under the threshold) on the pen.
SegmenterMaps PenOnBookWithoutItsCentre() {
  SegmenterMaps m;
  m.width = 24;
  m.height = 16;
  m.stride = 1;
  const size_t n = 24 * 16;
  m.semantic.assign(n, 0);
  m.semantic_score.assign(n, 0.9f);
  m.centre.assign(n, 0.0f);
  m.offset_u.assign(n, 0.0f);
  m.offset_v.assign(n, 0.0f);
  m.visible.assign(n, 1.0f);
  for (int v = 2; v < 14; ++v) {
    for (int u = 2; u < 22; ++u) {
      const size_t i = v * 24 + u;
      m.semantic[i] = (v == 9 || v == 10) && u >= 6 && u < 16 ? 2 : 1;
      m.offset_u[i] = static_cast<float>(11 - u);
      m.offset_v[i] = static_cast<float>(5 - v);
    }
  }
  m.centre[5 * 24 + 11] = 0.95f;
  m.centre[9 * 24 + 10] = 0.05f;
  return m;
}

// Labels the full-resolution pixels u0..u1, v0..v1 (inclusive) class `cls`.
void Paint(SegmenterMaps& m, int u0, int u1, int v0, int v1, uint8_t cls) {
  for (int v = v0; v <= v1; ++v) {
    for (int u = u0; u <= u1; ++u) m.semantic[static_cast<size_t>(v) * m.width + u] = cls;
  }
}

TEST(InstanceGrouping, AClassIslandBecomesAnInstance) {
  const SegmenterMaps m = PenOnBookWithoutItsCentre();
  GroupingOptions o;
  const std::vector<GroupedInstance> off = GroupInstances(m, o);
  ASSERT_EQ(off.size(), 1u);
  EXPECT_EQ(off[0].category_index, 0);
  EXPECT_EQ(off[0].mask.Area(), 240);

  o.island_min_px = 10;
  const std::vector<GroupedInstance> on = GroupInstances(m, o);
  ASSERT_EQ(on.size(), 2u);
  EXPECT_EQ(on[0].category_index, 0);
  EXPECT_EQ(on[0].mask.Area(), 220);
  EXPECT_FALSE(on[0].mask.At(8, 9));
  EXPECT_EQ(on[1].category_index, 1);
  EXPECT_EQ(on[1].mask.Area(), 20);
  EXPECT_EQ(on[1].bbox, (graph::BoxPx{6, 9, 10, 2}));
  EXPECT_NEAR(on[1].centre_u, 10.5, 1e-6);
  EXPECT_NEAR(on[1].centre_v, 9.5, 1e-6);
  EXPECT_NEAR(on[1].score, 0.05 * 0.9, 1e-6);  // its strongest heatmap value x its semantics

  // An island smaller than the minimum stays with the centre it voted for, and so does one
  // without a centre value of at least island_min_centre.
  o.island_min_px = 21;
  const std::vector<GroupedInstance> small = GroupInstances(m, o);
  ASSERT_EQ(small.size(), 1u);
  EXPECT_EQ(small[0].mask.Area(), 240);
  o.island_min_px = 10;
  o.island_min_centre = 0.06f;
  const std::vector<GroupedInstance> weak = GroupInstances(m, o);
  ASSERT_EQ(weak.size(), 1u);
  EXPECT_EQ(weak[0].mask.Area(), 240);
  // ... or one whose pixels the semantics are less sure of than island_min_semantic.
  o.island_min_centre = 0.05f;
  o.island_min_semantic = 0.95f;  // the maps' semantic score is 0.9
  const std::vector<GroupedInstance> unsure = GroupInstances(m, o);
  ASSERT_EQ(unsure.size(), 1u);
  EXPECT_EQ(unsure[0].mask.Area(), 240);
}

// The pen's centre was found, but only its right end (u 12..15) points at it: the left end's
// pixels point at the book's centre. As an island touching the pen's instance, the left end
// joins the pen, whatever the islands' minimum size.
TEST(InstanceGrouping, AClassIslandJoinsTheInstanceOfItsClassItTouches) {
  SegmenterMaps m = PenOnBookWithoutItsCentre();
  m.centre[9 * 24 + 14] = 0.8f;
  for (int v = 9; v <= 10; ++v) {
    for (int u = 12; u < 16; ++u) {
      m.offset_u[v * 24 + u] = static_cast<float>(14 - u);
      m.offset_v[v * 24 + u] = static_cast<float>(9 - v);
    }
  }
  GroupingOptions o;
  o.min_area_px = 5;
  const std::vector<GroupedInstance> off = GroupInstances(m, o);
  ASSERT_EQ(off.size(), 2u);
  EXPECT_EQ(off[0].mask.Area(), 232);  // the book keeps the pen's left end
  EXPECT_EQ(off[1].category_index, 1);
  EXPECT_EQ(off[1].mask.Area(), 8);

  o.island_min_px = 1000;
  const std::vector<GroupedInstance> on = GroupInstances(m, o);
  ASSERT_EQ(on.size(), 2u);
  EXPECT_EQ(on[0].category_index, 0);
  EXPECT_EQ(on[0].mask.Area(), 220);
  EXPECT_EQ(on[1].category_index, 1);
  EXPECT_EQ(on[1].mask.Area(), 20);
  EXPECT_EQ(on[1].bbox, (graph::BoxPx{6, 9, 10, 2}));
  EXPECT_NEAR(on[1].score, 0.8 * 0.9, 1e-6);

  // A thin object of a third class across the pen (u 10..11) cuts its left end (u 6..9) off:
  // within island_join_px of the pen's instance it still joins it; with 0 it is a pen of its
  // own.
  Paint(m, 10, 11, 9, 10, 3);
  o.island_min_px = 5;
  const std::vector<GroupedInstance> near = GroupInstances(m, o);
  ASSERT_EQ(near.size(), 2u);  // the third class's 4 px are too few for an instance
  EXPECT_EQ(near[1].category_index, 1);
  EXPECT_EQ(near[1].mask.Area(), 16);
  o.island_join_px = 0;
  o.island_min_centre = 0;  // the heatmap is 0 on the cut-off end
  const std::vector<GroupedInstance> apart = GroupInstances(m, o);
  ASSERT_EQ(apart.size(), 3u);
  EXPECT_EQ(apart[1].category_index, 1);
  EXPECT_EQ(apart[2].category_index, 1);
  EXPECT_EQ(apart[1].mask.Area() + apart[2].mask.Area(), 16);
}

// An island needs its category's minimum area too; one below it leaves its pixels with the
// centre they voted for.
TEST(InstanceGrouping, AnIslandNeedsItsCategorysMinimumArea) {
  const SegmenterMaps m = PenOnBookWithoutItsCentre();
  GroupingOptions o;
  o.island_min_px = 10;
  o.min_area_px_by_category = {10, 30};  // a pen needs 30 px; the island has 20
  const std::vector<GroupedInstance> out = GroupInstances(m, o);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].category_index, 0);
  EXPECT_EQ(out[0].mask.Area(), 240);
}

// A second pen (v 2..3, u 14..19: 12 px, its own bump at (18, 3)) beside the first (20 px):
// with room for one more centre beside the book's, the larger island gets it.
TEST(InstanceGrouping, IslandsFillTheRoomLeftLargestFirst) {
  SegmenterMaps m = PenOnBookWithoutItsCentre();
  Paint(m, 14, 19, 2, 3, 2);
  m.centre[3 * 24 + 18] = 0.05f;
  GroupingOptions o;
  o.island_min_px = 10;
  o.island_join_px = 2;  // the two pens are 6 rows apart: two islands
  o.max_instances = 3;
  const std::vector<GroupedInstance> both = GroupInstances(m, o);
  ASSERT_EQ(both.size(), 3u);
  EXPECT_EQ(both[1].mask.Area() + both[2].mask.Area(), 32);
  o.max_instances = 2;
  const std::vector<GroupedInstance> one = GroupInstances(m, o);
  ASSERT_EQ(one.size(), 2u);
  EXPECT_EQ(one[0].category_index, 0);
  EXPECT_EQ(one[0].mask.Area(), 220);  // 208 of its own and the second pen's 12, which stay
  EXPECT_EQ(one[1].category_index, 1);
  EXPECT_EQ(one[1].mask.Area(), 20);
}

// The two ends of a pen whose centre was missed, cut by a thin object across it (class 3,
// u 10..11), are 8 px each: too few alone, one pen of 16 px together, when within
// island_join_px of each other.
TEST(InstanceGrouping, NearbyIslandsOfOneClassAreOne) {
  SegmenterMaps m = PenOnBookWithoutItsCentre();
  Paint(m, 10, 11, 9, 10, 3);
  m.centre[9 * 24 + 10] = 0;
  m.centre[9 * 24 + 13] = 0.05f;  // the bump on the right end
  GroupingOptions o;
  o.island_min_px = 10;
  const std::vector<GroupedInstance> joined = GroupInstances(m, o);
  ASSERT_EQ(joined.size(), 2u);
  EXPECT_EQ(joined[1].category_index, 1);
  EXPECT_EQ(joined[1].mask.Area(), 16);
  EXPECT_EQ(joined[1].bbox, (graph::BoxPx{6, 9, 10, 2}));
  o.island_join_px = 0;
  const std::vector<GroupedInstance> apart = GroupInstances(m, o);
  ASSERT_EQ(apart.size(), 1u);
  EXPECT_EQ(apart[0].category_index, 0);
}

// An island's centre value is its own: the heatmap within the NMS window of a found peak is
// that peak's. A pen across the book's peak has none of its own.
TEST(InstanceGrouping, AnIslandDoesNotBorrowAPeaksValue) {
  SegmenterMaps m = PenOnBookWithoutItsCentre();
  Paint(m, 6, 15, 9, 10, 1);  // the pen moves from v 9..10 to 5..6
  Paint(m, 6, 15, 5, 6, 2);
  m.centre[9 * 24 + 10] = 0;
  GroupingOptions o;
  o.island_min_px = 10;
  ASSERT_EQ(GroupInstances(m, o).size(), 1u);  // the pen covers the book's peak cell (11, 5)
  o.island_min_centre = 0;
  const std::vector<GroupedInstance> any = GroupInstances(m, o);
  ASSERT_EQ(any.size(), 2u);
  EXPECT_EQ(any[1].category_index, 1);
  EXPECT_EQ(any[1].score, 0);
}

// With islands on, a frame whose heatmap has no peak above the threshold can still have an
// instance: every pixel voted for none, and the pen has a centre value of its own (the book,
// with none, does not become one).
TEST(InstanceGrouping, IslandsNeedNoPeak) {
  SegmenterMaps m = PenOnBookWithoutItsCentre();
  m.centre[5 * 24 + 11] = 0;
  EXPECT_TRUE(GroupInstances(m).empty());
  GroupingOptions o;
  o.island_min_px = 10;
  const std::vector<GroupedInstance> out = GroupInstances(m, o);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].category_index, 1);
  EXPECT_EQ(out[0].mask.Area(), 20);
  // At most max_instances centres in all.
  o.max_instances = 0;
  EXPECT_TRUE(GroupInstances(m, o).empty());
}

// At stride 2: the pen's centre was found but every pixel points at the book's (the maps of
// TheClassAwareVoteKeepsASmallObjectsPixels). The pen's pixels are an island that holds its
// peak, which no pixel voted for: they become that peak's instance.
TEST(InstanceGrouping, AnIslandTakesTheUnvotedPeakItHolds) {
  SegmenterMaps m = TwoSquares(1, 2);
  for (int hv = 0; hv < 8; ++hv) {
    for (int hu = 0; hu < 16; ++hu) {
      const int u = hu * 2, v = hv * 2;
      if (v < 4 || v >= 12 || u < 4 || u >= 20) continue;
      m.offset_u[hv * 16 + hu] = static_cast<float>(7.5 - u);
      m.offset_v[hv * 16 + hu] = static_cast<float>(7.5 - v);
    }
  }
  // Break the 64 / 64 tie towards the book: two of the pen's pixels are called book.
  m.semantic[4 * 32 + 19] = 1;
  m.semantic[5 * 32 + 19] = 1;
  GroupingOptions o;
  o.min_area_px = 10;
  ASSERT_EQ(GroupInstances(m, o).size(), 1u);
  o.island_min_px = 1000;  // no island large enough to stand alone
  const std::vector<GroupedInstance> out = GroupInstances(m, o);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].category_index, 0);
  EXPECT_EQ(out[0].mask.Area(), 66);
  EXPECT_EQ(out[1].category_index, 1);
  EXPECT_EQ(out[1].mask.Area(), 62);
  EXPECT_NEAR(out[1].score, 0.9 * 0.9, 1e-6);
}

// Islands of an object's own class change nothing when every pixel votes for its own object.
TEST(InstanceGrouping, ClassIslandsLeaveIdealMapsAsTheyAre) {
  GroupingOptions o;
  o.island_min_px = 1;
  const std::vector<GroupedInstance> on = GroupInstances(TwoSquares(1, 2), o);
  const std::vector<GroupedInstance> off = GroupInstances(TwoSquares(1, 2));
  ASSERT_EQ(on.size(), off.size());
  for (size_t k = 0; k < on.size(); ++k) EXPECT_EQ(on[k].mask.data, off[k].mask.data);
}

TEST(InstanceGrouping, SameClassTouchingObjectsStaySeparate) {
  const std::vector<GroupedInstance> out = GroupInstances(TwoSquares(3, 3));
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].mask.Area() + out[1].mask.Area(), 128);
  EXPECT_FALSE(out[0].mask.At(12, 5));
  EXPECT_TRUE(out[1].mask.At(12, 5));
}

TEST(InstanceGrouping, CategoryIsTheMajorityOfTheMask) {
  SegmenterMaps m = TwoSquares(1, 2);
  // 10 of A's 64 pixels say class 4: A stays class 1.
  for (int u = 4; u < 12; ++u) m.semantic[4 * 32 + u] = 4;
  m.semantic[5 * 32 + 4] = 4;
  m.semantic[5 * 32 + 5] = 4;
  const std::vector<GroupedInstance> out = GroupInstances(m);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].category_index, 0);
  EXPECT_EQ(out[0].mask.Area(), 64);  // the odd pixels still belong to it
}

TEST(InstanceGrouping, WeakPeaksAndTinyInstancesAreDropped) {
  SegmenterMaps m = TwoSquares(1, 2);
  m.centre[3 * 16 + 7] = 0.05f;  // below the threshold: B's pixels go to A if near enough
  GroupingOptions o;
  o.max_vote_distance_px = 4.0f;  // B's pixels point 8 px from A's centre: dropped
  std::vector<GroupedInstance> out = GroupInstances(m, o);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].mask.Area(), 64);
  o.min_area_px = 65;
  EXPECT_TRUE(GroupInstances(m, o).empty());
}

// Scores are peak x mean class probability: A 0.95 x 0.9 = 0.855, B 0.9 x 0.9 = 0.81. A
// minimum score between them keeps A alone; B's pixels stay unassigned, not given to A.
TEST(InstanceGrouping, InstancesBelowTheMinimumScoreAreDropped) {
  GroupingOptions o;
  o.min_score = 0.83;
  const std::vector<GroupedInstance> out = GroupInstances(TwoSquares(1, 2), o);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].category_index, 0);
  EXPECT_EQ(out[0].mask.Area(), 64);
  o.min_score = 0.8;
  EXPECT_EQ(GroupInstances(TwoSquares(1, 2), o).size(), 2u);
  o.min_score = 0.9;
  EXPECT_TRUE(GroupInstances(TwoSquares(1, 2), o).empty());
  // Per category: B's class (index 1) needs 0.9, A's keeps the global 0.5.
  o.min_score = 0.5;
  o.min_score_by_category = {0.5, 0.9};
  const std::vector<GroupedInstance> by = GroupInstances(TwoSquares(1, 2), o);
  ASSERT_EQ(by.size(), 1u);
  EXPECT_EQ(by[0].category_index, 0);
  EXPECT_DOUBLE_EQ(o.MinScoreOf(1), 0.9);
  EXPECT_DOUBLE_EQ(o.MinScoreOf(7), 0.5);  // beyond the list
}

TEST(InstanceGrouping, AMinimumAreaPerCategory) {
  // Both squares have 64 px: a minimum of 65 for class 2 (index 1) drops B only; the other
  // categories keep min_area_px.
  GroupingOptions o;
  o.min_area_px = 10;
  o.min_area_px_by_category = {10, 65};
  std::vector<GroupedInstance> out = GroupInstances(TwoSquares(1, 2), o);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].category_index, 0);
  EXPECT_EQ(o.MinAreaOf(1), 65);
  EXPECT_EQ(o.MinAreaOf(5), 10);              // beyond the list
  out = GroupInstances(TwoSquares(3, 2), o);  // class 3 (index 2) is beyond it: kept
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].category_index, 2);
}

TEST(InstanceGrouping, NoPeaksNoInstances) {
  SegmenterMaps m = TwoSquares(1, 2);
  std::fill(m.centre.begin(), m.centre.end(), 0.0f);
  EXPECT_TRUE(GroupInstances(m).empty());
}

TEST(InstanceGrouping, FindCentresKeepsOnePeakPerPlateau) {
  std::vector<float> c(5 * 5, 0.0f);
  c[2 * 5 + 2] = 0.7f;
  c[2 * 5 + 3] = 0.7f;  // a tie next to it: the first in raster order wins
  GroupingOptions o;
  o.nms_radius = 1;
  const std::vector<CentrePeak> p = FindCentres(c, 5, 5, o);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].u, 2);
  EXPECT_EQ(p[0].v, 2);
}

TEST(InstanceGrouping, APeakLiesAtTheCentreOfItsHeadCell) {
  // Stride 1: the pixel itself; 2: between pixels 2u and 2u + 1; 4: between 4u + 1 and 4u + 2.
  EXPECT_FLOAT_EQ(CalcFramePosition(5, 1), 5.0f);
  EXPECT_FLOAT_EQ(CalcFramePosition(5, 2), 10.5f);
  EXPECT_FLOAT_EQ(CalcFramePosition(5, 4), 21.5f);
  CentrePeak p;
  p.u = 5;
  p.v = 0;
  EXPECT_EQ(CalcFramePixel(p, 2, 224, 224), std::make_pair(11, 1));
  EXPECT_EQ(CalcFramePixel(p, 4, 224, 224), std::make_pair(22, 2));
  // Kept inside the frame.
  p.u = 111;
  EXPECT_EQ(CalcFramePixel(p, 2, 223, 224).first, 222);
}

TEST(InstanceGrouping, BadMapSizesNameTheMap) {
  SegmenterMaps m = TwoSquares(1, 2);
  m.offset_v.pop_back();
  try {
    GroupInstances(m);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("offset_v"), std::string::npos) << e.what();
  }
  m = TwoSquares(1, 2);
  m.stride = 3;
  EXPECT_THROW(GroupInstances(m), std::invalid_argument);
}

// A small round object (a 6 x 6 square, fully visible) whose pixels vote 20 for class 1 and
// 16 for class 2: the majority says class 1; a shape prior that knows class 1 as long and
// large and class 2 as small and round says class 2, and weight 0 leaves the majority.
TEST(InstanceGrouping, TheShapePriorOverrulesAThinMajority) {
  SegmenterMaps m;
  m.width = m.height = 16;
  m.stride = 2;
  m.semantic.assign(256, 0);
  m.semantic_score.assign(256, 0.9f);
  m.centre.assign(64, 0.0f);
  m.offset_u.assign(64, 0.0f);
  m.offset_v.assign(64, 0.0f);
  m.visible.assign(64, 1.0f);
  int k = 0;
  for (int v = 5; v < 11; ++v) {
    for (int u = 5; u < 11; ++u) m.semantic[v * 16 + u] = (k++ < 20) ? 1 : 2;
  }
  m.centre[3 * 8 + 3] = 0.9f;  // full-resolution centre 6.5, 6.5: every pixel within reach
  GroupingOptions o;
  o.min_area_px = 1;
  ASSERT_EQ(GroupInstances(m, o).size(), 1u);
  const GroupedInstance plain = GroupInstances(m, o)[0];
  EXPECT_EQ(plain.category_index, 0);
  EXPECT_NEAR(plain.log_full_area, std::log(36.0), 1e-9);
  EXPECT_NEAR(plain.log_elongation, 0.0, 1e-9);                     // a square: equal moments
  o.category_shapes = {{std::log(400.0), 0.3, std::log(6.0), 0.3},  // long and large
                       {std::log(36.0), 0.3, 0.0, 0.3}};            // small and round
  EXPECT_EQ(GroupInstances(m, o)[0].category_index, 0);             // weight 0: the majority
  o.shape_weight = 0.5;
  EXPECT_EQ(GroupInstances(m, o)[0].category_index, 1);
  // The prior's density: at the mean, -log sd per feature; one sd off costs 1/2.
  const CategoryShape s{1.0, 0.5, 2.0, 0.25};
  EXPECT_NEAR(ShapeLogLikelihood(s, 1.0, 2.0), -std::log(0.5) - std::log(0.25), 1e-12);
  EXPECT_NEAR(ShapeLogLikelihood(s, 1.5, 2.0), -0.5 - std::log(0.5) - std::log(0.25), 1e-12);
}

// Step 0: a key on a book whose pixels the network gives the book at 0.6 against the key's
// 0.35. With no bias the argmax calls them book, one instance; a key bias of log 2 turns them
// to key (0.35 x 2 > 0.6) and the key, whose centre the heatmap found, comes out whole. The
// score stays the unbiased probability, and the book's own pixels (key 0.05) stay book.
TEST(InstanceGrouping, ASemanticBiasGivesAnUnderCalledClassItsPixels) {
  SegmenterMaps m = TwoSquares(1, 1);  // classes: 0 background, 1 book, 2 key
  const size_t n = 32 * 16;
  m.semantic_prob.assign(3 * n, 0.0f);
  for (size_t i = 0; i < n; ++i) {
    const int u = static_cast<int>(i % 32);
    if (m.semantic[i] == 0) {
      m.semantic_prob[i] = 1.0f;
      continue;
    }
    const bool key = u >= 12;  // square B is the key
    m.semantic_prob[n + i] = key ? 0.6f : 0.9f;
    m.semantic_prob[2 * n + i] = key ? 0.35f : 0.05f;
    m.semantic_prob[i] = 1.0f - m.semantic_prob[n + i] - m.semantic_prob[2 * n + i];
  }
  GroupingOptions o;
  ApplySemanticBias({}, m);  // the plain argmax: book everywhere
  std::vector<GroupedInstance> out = GroupInstances(m, o);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].category_index, 0);
  EXPECT_EQ(out[1].category_index, 0);  // the key's centre, called book

  o.semantic_log_bias = {0.0f, static_cast<float>(std::log(2.0))};
  ApplySemanticBias(o.semantic_log_bias, m);
  EXPECT_EQ(m.semantic[6 * 32 + 14], 2);
  EXPECT_FLOAT_EQ(m.semantic_score[6 * 32 + 14], 0.35f);  // unbiased
  EXPECT_EQ(m.semantic[6 * 32 + 6], 1);                   // the book's own pixels
  EXPECT_EQ(m.semantic[0], 0);                            // and the background
  out = GroupInstances(m, o);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[1].category_index, 1);
  EXPECT_EQ(out[1].mask.Area(), 64);
  EXPECT_NEAR(out[1].score, 0.9 * 0.35, 1e-6);

  // The plain argmax again from the same probabilities: nothing was lost.
  ApplySemanticBias({}, m);
  EXPECT_EQ(m.semantic[6 * 32 + 14], 1);
  EXPECT_FLOAT_EQ(m.semantic_score[6 * 32 + 14], 0.6f);
}

TEST(InstanceGrouping, ASemanticBiasNeedsTheProbabilities) {
  SegmenterMaps m = TwoSquares(1, 2);
  EXPECT_THROW(ApplySemanticBias({0.5f}, m), std::invalid_argument);  // none kept
  m.semantic_prob.assign(3 * 32 * 16 + 1, 0.0f);
  EXPECT_THROW(ApplySemanticBias({0.5f}, m), std::invalid_argument);  // not whole planes
  m.semantic_prob.assign(3 * 32 * 16, 0.0f);
  EXPECT_THROW(ApplySemanticBias({0.5f, 0.5f, 0.5f}, m), std::invalid_argument);  // 2 classes
  EXPECT_NO_THROW(ApplySemanticBias({0.5f, 0.5f}, m));
}

}  // namespace
}  // namespace mqa::perception
