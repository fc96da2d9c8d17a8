// One frame's relations: the paper's four criteria at their boundaries, the
// depth rule for which object is above, and the mask mode on synthetic masks.

#include "components/common/scene_graph/relations.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <tuple>

namespace mqa::graph {
namespace {

constexpr int kW = 64, kH = 64;

// A detection with a box and no mask.
Detection BoxDet(int id, BoxPx box) {
  Detection d;
  d.id = id;
  d.category = "box";
  d.bbox = box;
  return d;
}

// Sets mask pixels of [u0, u1) x [v0, v1) (the mask sized kW x kH on first use).
void Fill(Mask& m, int u0, int v0, int u1, int v1, uint8_t value = 1) {
  if (m.width == 0) {
    m.width = kW;
    m.height = kH;
    m.data.assign(kW * kH, 0);
  }
  for (int v = v0; v < v1; ++v) {
    for (int u = u0; u < u1; ++u) m.data[v * kW + u] = value;
  }
}

// The tight box of a mask's pixels.
BoxPx BoxOf(const Mask& m) {
  int u0 = kW, v0 = kH, u1 = -1, v1 = -1;
  for (int v = 0; v < m.height; ++v) {
    for (int u = 0; u < m.width; ++u) {
      if (!m.At(u, v)) continue;
      u0 = std::min(u0, u);
      v0 = std::min(v0, v);
      u1 = std::max(u1, u);
      v1 = std::max(v1, v);
    }
  }
  return BoxPx{double(u0), double(v0), double(u1 - u0 + 1), double(v1 - v0 + 1)};
}

DepthMap FlatDepth(float z) {
  DepthMap d;
  d.width = kW;
  d.height = kH;
  d.data.assign(kW * kH, z);
  return d;
}

void SetDepth(DepthMap& d, const Mask& m, float z) {
  for (size_t k = 0; k < m.data.size(); ++k) {
    if (m.data[k]) d.data[k] = z;
  }
}

FrameDetections Frame(std::vector<Detection> dets) {
  FrameDetections f;
  f.episode_id = "ep";
  f.step = 4;
  f.width = kW;
  f.height = kH;
  f.detections = std::move(dets);
  return f;
}

// ---- the paper's criteria -------------------------------------------------------

TEST(RelationsTest, BoxMetrics) {
  // 30 x 10 boxes shifted by 10: overlap 200 of union 400.
  EXPECT_DOUBLE_EQ(BoxIou({0, 0, 30, 10}, {10, 0, 30, 10}), 0.5);
  EXPECT_DOUBLE_EQ(BoxIou({0, 0, 10, 10}, {10, 0, 10, 10}), 0.0);
  // 30 x 40 boxes (diagonal 50), centres 25 apart.
  EXPECT_DOUBLE_EQ(NormalisedCentreDistance({0, 0, 30, 40}, {25, 0, 30, 40}), 0.5);
  EXPECT_DOUBLE_EQ(NormalisedCentreDistance({0, 0, 30, 40}, {12, 66, 6, 8}), 1.0);
}

// Criterion (1): IoU >= 0.5 is stacked even where l alone would not be.
TEST(RelationsTest, PaperIouBoundary) {
  RelationOptions o;
  o.stacked_l = 0.3;  // isolate criterion (1): l is 0.316 here
  EXPECT_EQ(ClassifyPaper({0, 0, 30, 10}, {10, 0, 30, 10}, o), PairClass::kStacked);   // IoU 0.5
  EXPECT_EQ(ClassifyPaper({0, 0, 30, 10}, {10.5, 0, 30, 10}, o), PairClass::kNearby);  // 0.48
}

// Criterion (2): IoU < 0.5 and l < 0.5 is stacked; l = 0.5 is not.
TEST(RelationsTest, PaperCloseBoundary) {
  EXPECT_LT(BoxIou({0, 0, 30, 40}, {24.9, 0, 30, 40}), 0.5);
  EXPECT_EQ(ClassifyPaper({0, 0, 30, 40}, {24.9, 0, 30, 40}), PairClass::kStacked);
  EXPECT_EQ(ClassifyPaper({0, 0, 30, 40}, {25, 0, 30, 40}), PairClass::kNearby);
}

// Criteria (3) and (4): 0.5 <= l < 1 is nearby; l = 1 is none.
TEST(RelationsTest, PaperNearbyAndNoneBoundary) {
  EXPECT_EQ(ClassifyPaper({0, 0, 30, 40}, {49.9, 0, 30, 40}), PairClass::kNearby);
  EXPECT_EQ(ClassifyPaper({0, 0, 30, 40}, {50, 0, 30, 40}), PairClass::kNone);
  EXPECT_EQ(ClassifyPaper({0, 0, 30, 40}, {0, 80, 30, 40}), PairClass::kNone);
  // A centre distance and a larger diagonal both sqrt(3874): l is exactly 1, so none. (With
  // std::hypot, whose rounding is off by an ulp here on glibc 2.36, l came out just below 1 and
  // the pair was nearby.)
  EXPECT_EQ(NormalisedCentreDistance({0, 0, 45, 43}, {25, 57, 45, 43}), 1.0);
  EXPECT_EQ(ClassifyPaper({0, 0, 45, 43}, {25, 57, 45, 43}), PairClass::kNone);
}

TEST(RelationsTest, PaperFrameEdgesBothWaysAndNearbyOnce) {
  // 7 and 3 stacked (no mask, no depth: rule 3 by visible fraction), 3 and 5 nearby.
  Detection a = BoxDet(7, {0, 0, 30, 40});
  Detection b = BoxDet(3, {10, 0, 30, 40});
  Detection c = BoxDet(5, {50, 0, 30, 40});
  a.visible_fraction = 1.0;
  b.visible_fraction = 0.4;
  const std::vector<Edge> edges = CalcFrameRelations(Frame({a, b, c}), DepthMap{});
  const std::vector<Edge> expected = {
      {3, 5, Relation::kNearby, 4, EdgeSource::kObservedNow},
      {3, 7, Relation::kBelow, 4, EdgeSource::kObservedNow},
      {7, 3, Relation::kAbove, 4, EdgeSource::kObservedNow},
  };
  EXPECT_EQ(edges, expected);
}

// ---- which one is above -------------------------------------------------------

// Both masks have pixels in the box intersection: the nearer one is above.
TEST(RelationsTest, NearerMedianDepthIsAbove) {
  Detection a, b;
  a.id = 1;
  b.id = 2;
  Fill(a.mask, 10, 10, 30, 40);  // left part
  Fill(b.mask, 30, 10, 50, 40);  // right part
  a.bbox = {10, 10, 30, 30};     // boxes overlap over [30, 40) x [10, 40)
  b.bbox = {20, 10, 30, 30};
  DepthMap d = FlatDepth(1.0f);
  SetDepth(d, a.mask, 0.90f);
  SetDepth(d, b.mask, 0.95f);
  EXPECT_TRUE(CalcUpper(a, b, d));
  EXPECT_FALSE(CalcUpper(b, a, d));
  SetDepth(d, a.mask, 0.97f);
  EXPECT_FALSE(CalcUpper(a, b, d));
  EXPECT_TRUE(CalcUpper(b, a, d));
}

// Only one mask shows inside the intersection: it covers the other there.
TEST(RelationsTest, HiddenInsideTheOverlapIsBelow) {
  Detection lower, upper;
  lower.id = 1;
  upper.id = 2;
  Fill(lower.mask, 10, 10, 40, 40);
  Fill(lower.mask, 20, 20, 30, 30, 0);  // the hole the upper one covers
  Fill(upper.mask, 20, 20, 30, 30);
  lower.bbox = BoxOf(lower.mask);
  upper.bbox = BoxOf(upper.mask);
  // Even with a (wrong) depth saying the lower is nearer, visibility decides.
  DepthMap d = FlatDepth(1.0f);
  SetDepth(d, lower.mask, 0.90f);
  SetDepth(d, upper.mask, 0.95f);
  EXPECT_TRUE(CalcUpper(upper, lower, d));
  EXPECT_FALSE(CalcUpper(lower, upper, d));
  const std::vector<Edge> edges =
      CalcFrameRelations(Frame({lower, upper}), d);  // IoU 100 / 900 but l = 0
  ASSERT_EQ(edges.size(), 2u);
  EXPECT_EQ(edges[0], (Edge{1, 2, Relation::kBelow, 4, EdgeSource::kObservedNow}));
  EXPECT_EQ(edges[1], (Edge{2, 1, Relation::kAbove, 4, EdgeSource::kObservedNow}));
}

// ---- mask mode --------------------------------------------------------------------

RelationOptions MaskMode() {
  RelationOptions o;
  o.mode = RelationMode::kMask;
  return o;
}

TEST(RelationsTest, MaskModeStackedNeedsTouchAndDepthStep) {
  Detection lower, upper;
  lower.id = 4;
  upper.id = 9;
  Fill(lower.mask, 10, 10, 40, 40);
  Fill(lower.mask, 20, 20, 30, 30, 0);
  Fill(upper.mask, 20, 20, 30, 30);
  lower.bbox = BoxOf(lower.mask);
  upper.bbox = BoxOf(upper.mask);
  lower.visible_fraction = 0.89;  // the upper one covers 100 of its 900 pixels
  DepthMap d = FlatDepth(1.0f);
  SetDepth(d, lower.mask, 0.95f);
  SetDepth(d, upper.mask, 0.93f);  // 2 cm step
  EXPECT_EQ(CalcFrameRelations(Frame({lower, upper}), d, MaskMode()),
            (std::vector<Edge>{{4, 9, Relation::kBelow, 4, EdgeSource::kObservedNow},
                               {9, 4, Relation::kAbove, 4, EdgeSource::kObservedNow}}));
  // A 2 mm step is below the 3 mm threshold: touching, not stacked, so nearby.
  SetDepth(d, upper.mask, 0.948f);
  EXPECT_EQ(CalcFrameRelations(Frame({lower, upper}), d, MaskMode()),
            (std::vector<Edge>{{4, 9, Relation::kNearby, 4, EdgeSource::kObservedNow}}));
  // The paper's rule on the same boxes calls it stacked (l = 0).
  EXPECT_EQ(CalcFrameRelations(Frame({lower, upper}), d).size(), 2u);
}

// A detector's mask of the lower object bleeds a pixel onto the upper one: most pairs that
// touch lie on the upper surface on both sides, and the pairs farther apart see the step.
TEST(RelationsTest, MaskModeSamplesTheStepBeyondAnInexactBoundary) {
  Detection lower, upper;
  lower.id = 4;
  upper.id = 9;
  Fill(lower.mask, 10, 10, 40, 40);
  Fill(lower.mask, 21, 21, 29, 29, 0);  // the true hole is [20, 30)^2: 1 px of bleed
  Fill(upper.mask, 21, 21, 29, 29);
  lower.bbox = BoxOf(lower.mask);
  upper.bbox = BoxOf(upper.mask);
  lower.visible_fraction = 0.89;
  DepthMap d = FlatDepth(1.0f);
  Mask truth_upper;
  Fill(truth_upper, 20, 20, 30, 30);
  SetDepth(d, lower.mask, 0.95f);
  SetDepth(d, truth_upper, 0.93f);  // the surfaces where they really are
  RelationOptions o = MaskMode();
  o.min_covered_px = 1;
  const std::vector<Edge> stacked = {{4, 9, Relation::kBelow, 4, EdgeSource::kObservedNow},
                                     {9, 4, Relation::kAbove, 4, EdgeSource::kObservedNow}};
  EXPECT_EQ(CalcFrameRelations(Frame({lower, upper}), d, o), stacked);
  o.step_radius_px = o.touch_radius_px;  // the touching pairs alone: no step, nearby
  EXPECT_EQ(CalcFrameRelations(Frame({lower, upper}), d, o),
            (std::vector<Edge>{{4, 9, Relation::kNearby, 4, EdgeSource::kObservedNow}}));
}

TEST(RelationsTest, MaskModeGapsWithinTheRadiusTouch) {
  Detection a, b;
  a.id = 1;
  b.id = 2;
  Fill(a.mask, 10, 10, 20, 30);
  DepthMap d = FlatDepth(1.0f);
  // b starts 2 px after a's last column (gap of one empty column): touches.
  Fill(b.mask, 21, 10, 31, 30);
  a.bbox = BoxOf(a.mask);
  b.bbox = BoxOf(b.mask);
  b.visible_fraction = 0.8;  // partly under a
  SetDepth(d, a.mask, 0.90f);
  SetDepth(d, b.mask, 0.95f);
  std::vector<Edge> edges = CalcFrameRelations(Frame({a, b}), d, MaskMode());
  ASSERT_EQ(edges.size(), 2u);
  EXPECT_EQ(edges[0], (Edge{1, 2, Relation::kAbove, 4, EdgeSource::kObservedNow}));
  // The same contact and step, but b shows whole: a taller neighbour beside it, not on it.
  Detection whole = b;
  whole.visible_fraction = 1.0;
  edges = CalcFrameRelations(Frame({a, whole}), d, MaskMode());
  EXPECT_EQ(edges, (std::vector<Edge>{{1, 2, Relation::kNearby, 4, EdgeSource::kObservedNow}}));
  // Three empty columns apart: not touching, so only nearby whatever the depth.
  Detection far = b;
  far.mask = Mask{};
  Fill(far.mask, 23, 10, 33, 30);
  far.bbox = BoxOf(far.mask);
  d = FlatDepth(1.0f);
  SetDepth(d, a.mask, 0.90f);
  SetDepth(d, far.mask, 0.95f);
  edges = CalcFrameRelations(Frame({a, far}), d, MaskMode());
  EXPECT_EQ(edges, (std::vector<Edge>{{1, 2, Relation::kNearby, 4, EdgeSource::kObservedNow}}));
}

// ---- mask mode: the four cases of the rule -------------------------------------------

std::vector<Edge> Stacked(int upper, int lower) {
  return {{std::min(upper, lower), std::max(upper, lower),
           upper < lower ? Relation::kAbove : Relation::kBelow, 4, EdgeSource::kObservedNow},
          {std::max(upper, lower), std::min(upper, lower),
           upper < lower ? Relation::kBelow : Relation::kAbove, 4, EdgeSource::kObservedNow}};
}
const std::vector<Edge> kNearby12 = {{1, 2, Relation::kNearby, 4, EdgeSource::kObservedNow}};

// Stacked, touching: a 10 x 10 key (1) lies on a 30 x 30 book (2) at the book's centre; the
// book shows a ring of 800 px (visible 800 / 900), a 3.5 mm step across the key's rim.
TEST(RelationsTest, MaskModeStackedTouching) {
  Detection key, book;
  key.id = 1;
  book.id = 2;
  Fill(book.mask, 10, 10, 40, 40);
  Fill(book.mask, 20, 20, 30, 30, 0);
  Fill(key.mask, 20, 20, 30, 30);
  key.bbox = BoxOf(key.mask);
  book.bbox = BoxOf(book.mask);
  book.visible_fraction = 800.0 / 900.0;
  DepthMap d = FlatDepth(1.0f);
  SetDepth(d, book.mask, 0.970f);
  SetDepth(d, key.mask, 0.9665f);
  EXPECT_EQ(CalcFrameRelations(Frame({key, book}), d, MaskMode()), Stacked(1, 2));
  // The book hides no more than 10 px under the key (visible 800 / 810): less than 1 cm^2
  // (min_covered_px 15), not a stack, even with rule 3 relaxed.
  book.visible_fraction = 800.0 / 810.0;
  RelationOptions o = MaskMode();
  o.max_lower_visible_fraction = 1.0;
  EXPECT_EQ(CalcFrameRelations(Frame({key, book}), d, o), kNearby12);
  o.min_covered_px = 5;
  EXPECT_EQ(CalcFrameRelations(Frame({key, book}), d, o), Stacked(1, 2));
}

// Stacked with a gap: a pen (1) lies on a book (3) that lies on a tray (2); the book's ring
// separates the pen's mask from the tray's by 5 px. The camera sees pen on book and book on
// tray; with rule 5 on, pen over tray follows through the book (the pen's box lies inside
// the tray's), and without it (the default) it is not observed (the masks do not touch).
TEST(RelationsTest, MaskModeStackedWithAGapRelatesThroughTheStack) {
  Detection pen, tray, book;
  pen.id = 1;
  tray.id = 2;
  book.id = 3;
  Fill(tray.mask, 0, 0, 60, 60);
  Fill(tray.mask, 15, 15, 45, 45, 0);
  Fill(book.mask, 15, 15, 45, 45);
  Fill(book.mask, 20, 20, 40, 40, 0);
  Fill(pen.mask, 20, 20, 40, 40);
  for (Detection* det : {&pen, &tray, &book}) det->bbox = BoxOf(det->mask);
  tray.visible_fraction = 0.75;  // 2700 of 3600 px: 900 hidden under the book
  book.visible_fraction = 0.55;  // 500 of 900 px: 400 under the pen
  pen.visible_fraction = 1.0;
  DepthMap d = FlatDepth(1.0f);
  SetDepth(d, tray.mask, 0.98f);
  SetDepth(d, book.mask, 0.96f);
  SetDepth(d, pen.mask, 0.95f);
  const std::vector<Edge> pen_on_book_on_tray = {
      {1, 3, Relation::kAbove, 4, EdgeSource::kObservedNow},
      {2, 3, Relation::kBelow, 4, EdgeSource::kObservedNow},
      {3, 1, Relation::kBelow, 4, EdgeSource::kObservedNow},
      {3, 2, Relation::kAbove, 4, EdgeSource::kObservedNow},
  };
  std::vector<Edge> expected = pen_on_book_on_tray;
  expected.push_back({1, 2, Relation::kAbove, 4, EdgeSource::kObservedNow});
  expected.push_back({2, 1, Relation::kBelow, 4, EdgeSource::kObservedNow});
  std::sort(expected.begin(), expected.end(), [](const Edge& a, const Edge& b) {
    return std::tie(a.src, a.dst, a.relation) < std::tie(b.src, b.dst, b.relation);
  });
  RelationOptions o = MaskMode();
  o.through_stack_overlap_px = 15;
  EXPECT_EQ(CalcFrameRelations(Frame({pen, tray, book}), d, o), expected);
  // Rule 5 off: only the touching pairs are stacked; pen and tray are near (l < 1).
  o.through_stack_overlap_px = 0;
  expected = pen_on_book_on_tray;
  expected.insert(expected.begin(), {1, 2, Relation::kNearby, 4, EdgeSource::kObservedNow});
  EXPECT_EQ(CalcFrameRelations(Frame({pen, tray, book}), d, o), expected);
}

// Through a stack, but not over it: a long ruler (3) lies across two books, on the left one
// (2) with its left end and under a pen (1) at its right end; the pen's box and the book's
// do not overlap, so the pen is not over the book (rule 5 needs the boxes to overlap).
TEST(RelationsTest, MaskModeThroughAStackNeedsTheBoxesToOverlap) {
  Detection pen, book, ruler;
  pen.id = 1;
  book.id = 2;
  ruler.id = 3;
  Fill(book.mask, 2, 20, 22, 40);
  Fill(ruler.mask, 10, 27, 60, 33);
  Fill(book.mask, 10, 27, 22, 33, 0);  // the ruler covers part of the book
  Fill(pen.mask, 45, 24, 55, 36);
  Fill(ruler.mask, 45, 27, 55, 33, 0);  // the pen covers part of the ruler
  for (Detection* det : {&pen, &book, &ruler}) det->bbox = BoxOf(det->mask);
  book.visible_fraction = 328.0 / 400.0;
  ruler.visible_fraction = 240.0 / 300.0;
  pen.visible_fraction = 1.0;
  DepthMap d = FlatDepth(1.0f);
  SetDepth(d, book.mask, 0.98f);
  SetDepth(d, ruler.mask, 0.975f);
  SetDepth(d, pen.mask, 0.97f);
  RelationOptions o = MaskMode();
  o.through_stack_overlap_px = 15;
  const std::vector<Edge> edges = CalcFrameRelations(Frame({pen, book, ruler}), d, o);
  auto has = [&](int src, int dst, Relation r) {
    return std::count(edges.begin(), edges.end(), Edge{src, dst, r, 4, EdgeSource::kObservedNow});
  };
  EXPECT_EQ(has(1, 3, Relation::kAbove), 1);  // pen on ruler
  EXPECT_EQ(has(3, 2, Relation::kAbove), 1);  // ruler on book
  EXPECT_EQ(has(1, 2, Relation::kAbove), 0);  // not pen over book
  EXPECT_EQ(has(2, 1, Relation::kBelow), 0);
}

// Side by side, touching: a tall cup (1) stands beside a book (2) on the floor; the cup's rim,
// seen in perspective, hides a 1 px strip of the book along their 20 px contact, and the book
// is otherwise whole. The step is 8 cm, but what the cup covers (20 px of the book's 600) is
// the book's whole hidden area only if the book's visible fraction says so.
TEST(RelationsTest, MaskModeSideBySideTouchingIsNearby) {
  Detection cup, book;
  cup.id = 1;
  book.id = 2;
  Fill(cup.mask, 10, 20, 25, 40);
  Fill(book.mask, 25, 20, 55, 40);
  cup.bbox = BoxOf(cup.mask);
  book.bbox = BoxOf(book.mask);
  DepthMap d = FlatDepth(1.0f);
  SetDepth(d, cup.mask, 0.90f);
  SetDepth(d, book.mask, 0.98f);
  book.visible_fraction = 600.0 / 620.0;  // 20 px hidden: under 0.97, over 15 px
  // Rule 3 alone lets it through (0.968 < 0.97) and rule 4 too (20 >= 15): stacked.
  EXPECT_EQ(CalcFrameRelations(Frame({cup, book}), d, MaskMode()), Stacked(1, 2));
  // A 12 px strip (visible 600 / 612 = 0.980): whole enough for rule 3, nearby.
  book.visible_fraction = 600.0 / 612.0;
  EXPECT_EQ(CalcFrameRelations(Frame({cup, book}), d, MaskMode()), kNearby12);
  // Rule 3 relaxed: rule 4 still refuses a 12 px strip (less than 1 cm^2).
  RelationOptions o = MaskMode();
  o.max_lower_visible_fraction = 1.0;
  EXPECT_EQ(CalcFrameRelations(Frame({cup, book}), d, o), kNearby12);
  o.min_covered_px = 0;
  EXPECT_EQ(CalcFrameRelations(Frame({cup, book}), d, o), Stacked(1, 2));
}

// One partly covering another: a notebook (2) lies across the corner of a phone (1); the phone
// is also covered on its other side by a wallet (3). The phone's hidden area (400 px) is
// shared by the two along its occluded boundary: the notebook's 2-px band along 10 rows
// covers (20 / 40) * 400 = 200 px, the wallet's the other half; both are above it. With the
// wallet's share alone shrunk to a sliver, only the notebook is above the phone.
TEST(RelationsTest, MaskModeOnePartlyCoveringAnotherSharesTheHiddenArea) {
  Detection phone, notebook, wallet;
  phone.id = 1;
  notebook.id = 2;
  wallet.id = 3;
  Fill(phone.mask, 20, 20, 40, 40);  // 400 px visible of 800
  Fill(notebook.mask, 40, 10, 60, 30);
  Fill(wallet.mask, 0, 30, 20, 50);
  for (Detection* det : {&phone, &notebook, &wallet}) det->bbox = BoxOf(det->mask);
  phone.visible_fraction = 0.5;
  DepthMap d = FlatDepth(1.0f);
  SetDepth(d, phone.mask, 0.985f);
  SetDepth(d, notebook.mask, 0.975f);
  SetDepth(d, wallet.mask, 0.978f);
  std::vector<Edge> edges = CalcFrameRelations(Frame({phone, notebook, wallet}), d, MaskMode());
  std::vector<Edge> stacked;
  for (const Edge& e : edges) {
    if (e.relation != Relation::kNearby) stacked.push_back(e);
  }
  std::vector<Edge> expected = Stacked(2, 1);
  for (const Edge& e : Stacked(3, 1)) expected.push_back(e);
  std::sort(expected.begin(), expected.end(), [](const Edge& a, const Edge& b) {
    return std::tie(a.src, a.dst, a.relation) < std::tie(b.src, b.dst, b.relation);
  });
  EXPECT_EQ(stacked, expected);
  // The phone mostly visible (hidden 20 px): each neighbour covers about 10 px, < 15.
  phone.visible_fraction = 400.0 / 420.0;
  edges = CalcFrameRelations(Frame({phone, notebook, wallet}), d, MaskMode());
  for (const Edge& e : edges) EXPECT_EQ(e.relation, Relation::kNearby) << e.src << " " << e.dst;
}

// Rectangles painted in order (a later one covers an earlier one), each nearer the camera than
// the one before, some depth pixels missing; visible fractions from what was painted.
FrameDetections PaintedFrame(std::mt19937& rng, int objects, DepthMap* depth) {
  *depth = FlatDepth(1.0f);
  std::vector<int> owner(kW * kH, -1), painted(objects, 0);
  std::uniform_int_distribution<int> size(6, 20), pos(0, kW - 20);
  for (int i = 0; i < objects; ++i) {
    const int u0 = pos(rng), v0 = pos(rng), u1 = u0 + size(rng), v1 = v0 + size(rng);
    for (int v = v0; v < v1; ++v) {
      for (int u = u0; u < u1; ++u) {
        owner[v * kW + u] = i;
        depth->data[v * kW + u] = 0.99f - 0.01f * static_cast<float>(i);
      }
    }
    painted[i] = (u1 - u0) * (v1 - v0);
  }
  for (int k = 0; k < kW * kH; k += 37) depth->data[k] = std::nanf("");
  std::vector<Detection> dets;
  for (int i = 0; i < objects; ++i) {
    Detection d = BoxDet(10 + i, {});
    d.mask = Mask{kW, kH, std::vector<uint8_t>(kW * kH, 0)};
    int shown = 0;
    for (int k = 0; k < kW * kH; ++k) shown += d.mask.data[k] = owner[k] == i;
    if (shown == 0) continue;
    d.bbox = BoxOf(d.mask);
    d.visible_fraction = static_cast<double>(shown) / painted[i];
    dets.push_back(std::move(d));
  }
  return Frame(std::move(dets));
}

// The buffers a caller keeps are only buffers: frames of every size give with one reused
// scratch what they give alone.
TEST(RelationsTest, MaskModeScratchIsOnlyABuffer) {
  std::mt19937 rng(5);
  RelationScratch scratch;
  int stacked = 0, nearby = 0;
  for (int frame = 0; frame < 40; ++frame) {
    DepthMap depth;
    const FrameDetections f = PaintedFrame(rng, 2 + frame % 11, &depth);
    if (frame % 10 == 9) depth = DepthMap{};  // now and then a frame without depth
    const std::vector<Edge> alone = CalcFrameRelations(f, depth, MaskMode());
    EXPECT_EQ(CalcFrameRelations(f, depth, MaskMode(), &scratch), alone) << "frame " << frame;
    for (const Edge& e : alone) (e.relation == Relation::kNearby ? nearby : stacked) += 1;
  }
  EXPECT_GT(stacked, 20);  // the frames are not trivial
  EXPECT_GT(nearby, 20);
}

// ---- learned mode -------------------------------------------------------------------

// A scorer with a rule of its own: stacked when the median step says the first is nearer by
// more than 1 cm (feature 6) and the first's category is "pen" (the one-hot after the
// geometric features); it counts the rows it saw.
class StepScorer final : public PairScorer {
 public:
  const std::vector<std::string>& categories() const override { return categories_; }
  double threshold() const override { return 0.5; }
  double Score(const float* f) const override {
    ++calls;
    return f[6] > 0.01f && f[kPairGeometricFeatures + 1] == 1.0f ? 0.9 : 0.1;
  }
  mutable int calls = 0;

 private:
  std::vector<std::string> categories_ = {"box", "pen"};
};

TEST(RelationsTest, PairFeaturesOfBothOrdersMirrorEachOther) {
  std::mt19937 rng(11);
  RelationScratch s;
  const std::vector<std::string> cats = {"box", "pen"};
  int pairs = 0;
  for (int frame = 0; frame < 10; ++frame) {
    DepthMap depth;
    const FrameDetections f = PaintedFrame(rng, 3 + frame, &depth);
    CalcPairFeatures(f, depth, MaskMode(), cats, &s);
    const int cols = PairFeatureCount(cats.size());
    ASSERT_EQ(s.pair_features.size(), s.pair_first.size() * cols);
    ASSERT_EQ(s.pair_first.size() % 2, 0u);
    for (size_t r = 0; r < s.pair_first.size(); r += 2, ++pairs) {
      const float* ab = &s.pair_features[r * cols];
      const float* ba = &s.pair_features[(r + 1) * cols];
      EXPECT_EQ(s.pair_first[r], s.pair_second[r + 1]);
      EXPECT_EQ(s.pair_second[r], s.pair_first[r + 1]);
      EXPECT_EQ(ab[0], ba[1]);   // touching pixels swap
      EXPECT_EQ(ab[4], ba[4]);   // the same steps
      EXPECT_EQ(ab[5], -ba[7]);  // quantiles mirror
      EXPECT_EQ(ab[6], -ba[6]);
      EXPECT_EQ(ab[8], ba[9]);
      EXPECT_EQ(ab[10], ba[11]);  // areas swap
      EXPECT_FLOAT_EQ(ab[20], -ba[20]);
      EXPECT_EQ(ab[23], ba[23]);  // box IoU is symmetric
      EXPECT_EQ(ab[36], ba[37]);  // depths along the contact swap
      EXPECT_FLOAT_EQ(ab[38], -ba[38]);
      // One-hot: a's category then b's, swapped in the other order; every detection of
      // PaintedFrame is a "box".
      EXPECT_EQ(ab[kPairGeometricFeatures], 1.0f);
      EXPECT_EQ(ab[kPairGeometricFeatures + 3], 0.0f);
    }
  }
  EXPECT_GT(pairs, 30);
  EXPECT_EQ(PairFeatureNames().size(), static_cast<size_t>(kPairGeometricFeatures));
}

TEST(RelationsTest, LearnedModeStacksWhatTheScorerSays) {
  // A pen on a book-sized box, and a box of the same size beside it with the same step.
  Detection lower, pen, side;
  lower.id = 4;
  lower.category = "box";
  pen.id = 9;
  pen.category = "pen";
  side.id = 12;
  side.category = "box";
  Fill(lower.mask, 10, 10, 40, 40);
  Fill(lower.mask, 20, 20, 30, 30, 0);
  Fill(pen.mask, 20, 20, 30, 30);
  Fill(side.mask, 41, 10, 50, 40);
  lower.bbox = BoxOf(lower.mask);
  pen.bbox = BoxOf(pen.mask);
  side.bbox = BoxOf(side.mask);
  DepthMap d = FlatDepth(1.0f);
  SetDepth(d, lower.mask, 0.95f);
  SetDepth(d, pen.mask, 0.93f);
  SetDepth(d, side.mask, 0.93f);
  RelationOptions o;
  o.mode = RelationMode::kLearned;
  EXPECT_THROW(CalcFrameRelations(Frame({lower, pen, side}), d, o), std::invalid_argument);
  auto scorer = std::make_shared<StepScorer>();
  o.scorer = scorer;
  const std::vector<Edge> edges = CalcFrameRelations(Frame({lower, pen, side}), d, o);
  // The pen is above the lower box; the side box, a "box", is only nearby.
  EXPECT_EQ(edges, (std::vector<Edge>{{4, 9, Relation::kBelow, 4, EdgeSource::kObservedNow},
                                      {4, 12, Relation::kNearby, 4, EdgeSource::kObservedNow},
                                      {9, 4, Relation::kAbove, 4, EdgeSource::kObservedNow},
                                      {9, 12, Relation::kNearby, 4, EdgeSource::kObservedNow}}));
  EXPECT_EQ(scorer->calls, 4);  // two candidate pairs (pen-box, box-side), both orders
  // The threshold may be overridden: above 0.9 nothing is stacked, below 0.1 every candidate.
  o.learned_threshold = 0.95;
  for (const Edge& e : CalcFrameRelations(Frame({lower, pen, side}), d, o)) {
    EXPECT_EQ(e.relation, Relation::kNearby);
  }
  o.learned_threshold = 0.05;
  // The box-side pair ties at 0.1: the first of the pair (the lower box) is above.
  EXPECT_EQ(CalcFrameRelations(Frame({lower, pen, side}), d, o),
            (std::vector<Edge>{{4, 9, Relation::kBelow, 4, EdgeSource::kObservedNow},
                               {4, 12, Relation::kAbove, 4, EdgeSource::kObservedNow},
                               {9, 4, Relation::kAbove, 4, EdgeSource::kObservedNow},
                               {9, 12, Relation::kNearby, 4, EdgeSource::kObservedNow},
                               {12, 4, Relation::kBelow, 4, EdgeSource::kObservedNow}}));
  o.learned_threshold = 1.5;
  EXPECT_THROW(CalcFrameRelations(Frame({lower, pen, side}), d, o), std::invalid_argument);
  EXPECT_EQ(ParseRelationMode("learned"), RelationMode::kLearned);
  EXPECT_EQ(RelationModeName(RelationMode::kLearned), "learned");
}

// The learned rule: stacked when either order reaches the threshold, the higher order upper,
// the first on ties.
TEST(RelationsTest, LearnedStackDecidesByTheHigherOrder) {
  EXPECT_EQ(LearnedStack(0.2, 0.3, 0.4), -1);
  EXPECT_EQ(LearnedStack(0.4, 0.1, 0.4), 0);
  EXPECT_EQ(LearnedStack(0.1, 0.4, 0.4), 1);
  EXPECT_EQ(LearnedStack(0.6, 0.6, 0.4), 0);
  EXPECT_EQ(LearnedStack(0.5, 0.7, 0.4), 1);
  EXPECT_EQ(LearnedStack(0.0, 0.0, 0.0), 0);
}

TEST(RelationsTest, SizeMismatchThrows) {
  Detection a = BoxDet(1, {0, 0, 5, 5});
  a.mask = Mask{3, 3, std::vector<uint8_t>(9, 1)};
  EXPECT_THROW(CalcFrameRelations(Frame({a}), DepthMap{}), std::invalid_argument);
  DepthMap small{2, 2, std::vector<float>(4, 1.0f)};
  EXPECT_THROW(CalcFrameRelations(Frame({BoxDet(1, {0, 0, 5, 5})}), small), std::invalid_argument);
  EXPECT_EQ(ParseRelationMode("mask"), RelationMode::kMask);
  EXPECT_THROW(ParseRelationMode("boxes"), std::invalid_argument);
}

}  // namespace
}  // namespace mqa::graph
