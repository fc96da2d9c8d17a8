// The dynamic graph on scripted sequences of hand-built detections: ids survive
// pushes, revealed objects get new ids and inferred edges, hidden objects are
// kept and counted once, history edges survive, and bad input changes nothing.

#include "components/graph_store/core/dynamic_graph.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace mqa::graph_store {
namespace {

using graph::BoxPx;
using graph::Detection;
using graph::Edge;
using graph::EdgeSource;
using graph::FrameDetections;
using graph::Relation;
using graph::SceneGraph;

constexpr int kSize = 224;

Detection Det(int id, const std::string& category, BoxPx box, double visible = 1.0) {
  Detection d;
  d.id = id;
  d.category = category;
  d.score = 0.9;
  d.bbox = box;
  d.visible_fraction = visible;
  return d;
}

FrameDetections Frame(int step, std::vector<Detection> dets, std::string episode = "ep-1") {
  FrameDetections f;
  f.episode_id = std::move(episode);
  f.step = step;
  f.width = kSize;
  f.height = kSize;
  f.detections = std::move(dets);
  return f;
}

// A push from grid cell (gx, gy) along direction d.
PushCore Push(int gx, int gy, int d) { return PushCore{gx, gy, d, true}; }

int SeenCount(const SceneGraph& g) {
  int n = 0;
  for (const auto& node : g.nodes) n += node.seen ? 1 : 0;
  return n;
}

bool HasEdge(const SceneGraph& g, const Edge& e) {
  for (const Edge& x : g.edges) {
    if (x == e) return true;
  }
  return false;
}

// A book pushed 52 px along +u keeps its id; without the push it would not.
TEST(DynamicGraphTest, PushedObjectKeepsItsId) {
  for (bool with_push : {true, false}) {
    DynamicGraph g;
    g.Update(Frame(0, {Det(10, "book", {40, 40, 30, 30}), Det(11, "cup", {150, 150, 20, 20})}), {});
    const int book = g.last_assignment().at(10), cup = g.last_assignment().at(11);
    // Push from pixel (36, 52) along +u: the book's centre goes 55 -> 107.
    const std::optional<PushCore> push =
        with_push ? std::optional<PushCore>(Push(4, 6, 0)) : std::nullopt;
    g.Update(Frame(1, {Det(20, "book", {92, 40, 30, 30}), Det(21, "cup", {150, 150, 20, 20})}), {},
             push);
    EXPECT_EQ(g.last_assignment().at(21), cup);
    if (with_push) {
      EXPECT_EQ(g.last_assignment().at(20), book);
      EXPECT_EQ(g.graph().nodes.size(), 2u);
      EXPECT_EQ(g.graph().FindNode(book)->bbox, (BoxPx{92, 40, 30, 30}));
      EXPECT_EQ(g.graph().FindNode(book)->first_step, 0);
      EXPECT_EQ(g.graph().FindNode(book)->last_step, 1);
    } else {
      EXPECT_NE(g.last_assignment().at(20), book);
      EXPECT_EQ(g.graph().nodes.size(), 3u);
    }
  }
}

// A push moves the book away and reveals a cup where it lay: a new id and
// `cup below book` as inferred.
TEST(DynamicGraphTest, RevealedObjectGetsNewIdAndInferredEdge) {
  DynamicGraph g;
  g.Update(Frame(0, {Det(1, "book", {60, 60, 40, 40})}), {});
  const int book = g.last_assignment().at(1);
  g.Update(Frame(1, {Det(1, "book", {116, 60, 40, 40}), Det(2, "cup", {65, 65, 25, 25}, 0.6)}), {},
           Push(6, 9, 0));
  ASSERT_EQ(g.last_assignment().at(1), book);
  const int cup = g.last_assignment().at(2);
  EXPECT_NE(cup, book);
  EXPECT_TRUE(HasEdge(g.graph(), {cup, book, Relation::kBelow, 1, EdgeSource::kInferred}));
  EXPECT_TRUE(HasEdge(g.graph(), {book, cup, Relation::kAbove, 1, EdgeSource::kInferred}));
  EXPECT_EQ(g.graph().edges.size(), 2u);
  EXPECT_TRUE(g.graph().IsUnder(cup, book));
  // The next frame, nothing moved: the inference is kept, with its step.
  g.Update(Frame(2, {Det(1, "book", {116, 60, 40, 40}), Det(2, "cup", {65, 65, 25, 25}, 0.6)}), {});
  EXPECT_TRUE(HasEdge(g.graph(), {cup, book, Relation::kBelow, 1, EdgeSource::kInferred}));
  EXPECT_EQ(g.graph().edges.size(), 2u);
}

// Without a push nothing is inferred: the cup is just new.
TEST(DynamicGraphTest, NoPushNoInference) {
  DynamicGraph g;
  g.Update(Frame(0, {Det(1, "book", {60, 60, 40, 40})}), {});
  g.Update(Frame(1, {Det(1, "book", {100, 60, 40, 40}), Det(2, "cup", {65, 65, 25, 25}, 0.6)}), {});
  ASSERT_EQ(g.graph().edges.size(), 1u);  // observed: nearby (l = 0.75)
  EXPECT_EQ(g.graph().edges[0].relation, Relation::kNearby);
  EXPECT_EQ(g.graph().edges[0].source, EdgeSource::kObservedNow);
}

// A learned detector's category flips between frames: a detection of another category in the
// same place continues the node (one object, counted once) and the node takes the category with
// the highest summed score. Elsewhere, or with the switch off, another category is a new node.
TEST(DynamicGraphTest, AFlippedCategoryInPlaceContinuesTheNode) {
  auto det = [](int id, const std::string& category, BoxPx box, double score) {
    Detection d = Det(id, category, box);
    d.score = score;
    return d;
  };
  DynamicGraph g;
  g.Update(Frame(0, {det(1, "keyboard", {40, 40, 80, 30}, 0.9)}), {});
  const int keyboard = g.last_assignment().at(1);
  // The same box called a calculator, less sure: the same node, still a keyboard.
  g.Update(Frame(1, {det(1, "calculator", {42, 41, 78, 30}, 0.4)}), {});
  EXPECT_EQ(g.last_assignment().at(1), keyboard);
  ASSERT_EQ(g.graph().nodes.size(), 1u);
  EXPECT_EQ(g.graph().FindNode(keyboard)->category, "keyboard");
  EXPECT_TRUE(g.graph().NodesOf("calculator").empty());
  // Called a calculator twice more: 0.9 against 0.4 + 0.4 (a keyboard), then + 0.4 (a calculator).
  g.Update(Frame(2, {det(1, "calculator", {42, 41, 78, 30}, 0.4)}), {});
  EXPECT_EQ(g.graph().FindNode(keyboard)->category, "keyboard");
  g.Update(Frame(3, {det(1, "calculator", {42, 41, 78, 30}, 0.4)}), {});
  EXPECT_EQ(g.last_assignment().at(1), keyboard);
  EXPECT_EQ(g.graph().FindNode(keyboard)->category, "calculator");
  EXPECT_EQ(g.graph().nodes.size(), 1u);
  // Another category away from the node's place (IoU < 0.5) is another object.
  g.Update(Frame(4, {det(1, "calculator", {42, 41, 78, 30}, 0.9),
                     det(2, "keyboard", {120, 120, 80, 30}, 0.9)}),
           {});
  EXPECT_EQ(g.last_assignment().at(1), keyboard);
  EXPECT_NE(g.last_assignment().at(2), keyboard);
  EXPECT_EQ(g.graph().nodes.size(), 2u);

  // With the switch off, the flip makes a second node.
  DynamicGraphOptions strict;
  strict.category_switch_min_iou = 1.5;
  DynamicGraph h(strict);
  h.Update(Frame(0, {det(1, "keyboard", {40, 40, 80, 30}, 0.9)}), {});
  h.Update(Frame(1, {det(1, "calculator", {42, 41, 78, 30}, 0.6)}), {});
  EXPECT_EQ(h.graph().nodes.size(), 2u);
  EXPECT_EQ(h.graph().NodesOf("keyboard").size(), 1u);
  EXPECT_EQ(h.graph().NodesOf("calculator").size(), 1u);
}

// A box pushed over the cup hides it (kept, not visible), pushed back reveals
// it: the same id, counted once.
TEST(DynamicGraphTest, HiddenThenRevealedKeepsItsIdAndIsCountedOnce) {
  DynamicGraph g;
  g.Update(Frame(0, {Det(1, "book", {20, 60, 40, 40}), Det(2, "cup", {100, 60, 20, 20}, 0.7),
                     Det(3, "box", {150, 60, 30, 30})}),
           {});
  const int book = g.last_assignment().at(1), cup = g.last_assignment().at(2),
            box = g.last_assignment().at(3);
  // Push the box along -u from pixel (188, 76): it comes to lie over the cup.
  g.Update(Frame(1, {Det(1, "book", {20, 60, 40, 40}), Det(3, "box", {100, 60, 30, 30})}), {},
           Push(23, 9, 4));
  EXPECT_EQ(g.last_assignment().at(3), box);
  ASSERT_NE(g.graph().FindNode(cup), nullptr);
  EXPECT_FALSE(g.graph().FindNode(cup)->visible_now);
  EXPECT_TRUE(g.graph().FindNode(cup)->seen);
  EXPECT_EQ(g.graph().FindNode(cup)->last_step, 0);
  EXPECT_EQ(SeenCount(g.graph()), 3);
  // Push it back along +u from pixel (92, 76): the cup shows again.
  g.Update(Frame(2, {Det(7, "book", {20, 60, 40, 40}), Det(8, "cup", {100, 60, 20, 20}, 0.7),
                     Det(9, "box", {150, 60, 30, 30})}),
           {}, Push(11, 9, 0));
  EXPECT_EQ(g.last_assignment().at(7), book);
  EXPECT_EQ(g.last_assignment().at(8), cup);
  EXPECT_EQ(g.last_assignment().at(9), box);
  EXPECT_EQ(g.graph().nodes.size(), 3u);
  EXPECT_EQ(SeenCount(g.graph()), 3);
  EXPECT_TRUE(g.graph().FindNode(cup)->visible_now);
  EXPECT_EQ(g.graph().FindNode(cup)->first_step, 0);
  EXPECT_EQ(g.graph().FindNode(cup)->last_step, 2);
  // The box lay where the cup shows now: inferred on top of it.
  EXPECT_TRUE(g.graph().IsUnder(cup, box));
}

// Relocations: the box's placements record where it was first seen and where each push left
// it (hidden at step 1: no entry; pushed back at step 2: one); the book never moved (one entry),
// and small jitter below moved_px is not a relocation.
TEST(DynamicGraphTest, PlacementsRecordEachRelocation) {
  DynamicGraph g;
  g.Update(Frame(0, {Det(1, "book", {20, 60, 40, 40}), Det(2, "cup", {100, 60, 20, 20}, 0.7),
                     Det(3, "box", {150, 60, 30, 30})}),
           {});
  const int book = g.last_assignment().at(1), cup = g.last_assignment().at(2),
            box = g.last_assignment().at(3);
  g.Update(Frame(1, {Det(1, "book", {21, 61, 40, 40}), Det(3, "box", {100, 60, 30, 30})}), {},
           Push(23, 9, 4));
  g.Update(Frame(2, {Det(7, "book", {20, 60, 40, 40}), Det(8, "cup", {100, 60, 20, 20}, 0.7),
                     Det(9, "box", {150, 60, 30, 30})}),
           {}, Push(11, 9, 0));
  ASSERT_EQ(g.last_assignment().at(9), box);
  const graph::Node* b = g.graph().FindNode(box);
  ASSERT_EQ(b->placements.size(), 3u);
  EXPECT_EQ(b->Relocations(), 2);
  EXPECT_EQ(b->placements[0].step, 0);
  EXPECT_EQ(b->placements[0].bbox, (BoxPx{150, 60, 30, 30}));
  EXPECT_EQ(b->placements[1].step, 1);
  EXPECT_EQ(b->placements[1].bbox, (BoxPx{100, 60, 30, 30}));
  EXPECT_EQ(b->placements[2].step, 2);
  EXPECT_EQ(b->placements[2].bbox, (BoxPx{150, 60, 30, 30}));
  EXPECT_EQ(g.graph().FindNode(book)->Relocations(), 0);  // 1.4 px jitter < moved_px 4
  ASSERT_EQ(g.graph().FindNode(cup)->placements.size(), 1u);
  EXPECT_EQ(g.graph().FindNode(cup)->placements[0].step, 0);
  // The history survives a restore from the graph's JSON.
  DynamicGraph restored;
  restored.Restore(graph::SceneGraphFromJson(graph::ToJson(g.graph())));
  EXPECT_EQ(restored.graph().FindNode(box)->placements, b->placements);
}

// Two books side by side pushed together: ids follow the objects, in both
// alignment modes (the same shift for all is the case the key node handles).
TEST(DynamicGraphTest, TwoObjectsMovedTogetherKeepTheirIds) {
  for (AlignmentMode mode : {AlignmentMode::kTracked, AlignmentMode::kPaper}) {
    DynamicGraphOptions o;
    o.alignment = mode;
    DynamicGraph g(o);
    g.Update(Frame(0, {Det(1, "book", {40, 100, 24, 24}), Det(2, "book", {66, 100, 24, 24})}), {});
    const int p = g.last_assignment().at(1), q = g.last_assignment().at(2);
    // Push from pixel (28, 108) along +u: both move 40 px.
    g.Update(Frame(1, {Det(5, "book", {106, 100, 24, 24}), Det(6, "book", {80, 100, 24, 24})}), {},
             Push(3, 13, 0));
    EXPECT_EQ(g.last_assignment().at(6), p) << AlignmentModeName(mode);
    EXPECT_EQ(g.last_assignment().at(5), q) << AlignmentModeName(mode);
    EXPECT_EQ(g.graph().nodes.size(), 2u);
  }
}

// A push moves one book and leaves its neighbour: tracked follows both; the
// paper's single key-node shift moves the neighbour too and loses it.
TEST(DynamicGraphTest, PaperKeyNodeMisalignsWhenObjectsMoveDifferently) {
  auto run = [](AlignmentMode mode) {
    DynamicGraphOptions o;
    o.alignment = mode;
    DynamicGraph g(o);
    g.Update(Frame(0, {Det(1, "book", {40, 100, 24, 24}), Det(2, "book", {40, 130, 24, 24}),
                       Det(3, "book", {90, 100, 24, 24})}),
             {});
    // Push along +u at row 112: book 1 moves 40 px into 3's neighbourhood; 2 and 3 stay.
    g.Update(Frame(1, {Det(1, "book", {80, 100, 24, 24}), Det(2, "book", {40, 130, 24, 24}),
                       Det(3, "book", {120, 100, 24, 24})}),
             {}, Push(3, 13, 0));
    return g.graph().nodes.size();
  };
  EXPECT_EQ(run(AlignmentMode::kTracked), 3u);
  EXPECT_GT(run(AlignmentMode::kPaper), 3u);
}

// B lay on A; B is pushed off: both visible and unrelated now, but `A below B`
// stays as observed earlier, with its step.
TEST(DynamicGraphTest, RelationsArePutIntoHistoryWhenAPushDestroysThem) {
  DynamicGraph g;
  g.Update(Frame(0, {Det(1, "book", {60, 60, 40, 40}, 0.5), Det(2, "box", {70, 70, 30, 30})}), {});
  const int a = g.last_assignment().at(1), b = g.last_assignment().at(2);
  ASSERT_TRUE(HasEdge(g.graph(), {a, b, Relation::kBelow, 0, EdgeSource::kObservedNow}));
  g.Update(Frame(1, {Det(1, "book", {60, 60, 40, 40}, 1.0), Det(2, "box", {122, 70, 30, 30})}), {},
           Push(8, 10, 0));
  EXPECT_EQ(g.last_assignment().at(2), b);
  EXPECT_TRUE(HasEdge(g.graph(), {a, b, Relation::kBelow, 0, EdgeSource::kObservedEarlier}));
  EXPECT_TRUE(HasEdge(g.graph(), {b, a, Relation::kAbove, 0, EdgeSource::kObservedEarlier}));
  EXPECT_EQ(g.graph().edges.size(), 2u);
  // A later frame with nothing moved keeps the history (B's move came after step 0).
  g.Update(Frame(2, {Det(1, "book", {60, 60, 40, 40}, 1.0), Det(2, "box", {122, 70, 30, 30})}), {});
  EXPECT_EQ(g.graph().edges.size(), 2u);
  // So does a graph restored from the store (a restarted node).
  DynamicGraph restored;
  restored.Restore(g.graph());
  restored.Update(
      Frame(3, {Det(1, "book", {60, 60, 40, 40}, 1.0), Det(2, "box", {122, 70, 30, 30})}), {});
  EXPECT_TRUE(HasEdge(restored.graph(), {a, b, Relation::kBelow, 0, EdgeSource::kObservedEarlier}));
  EXPECT_EQ(restored.graph().edges.size(), 2u);
}

// Static objects re-observed unrelated contradict an older edge: it is dropped.
TEST(DynamicGraphTest, ContradictedOldEdgeIsDropped) {
  DynamicGraph g;
  // Nearby at step 0 (l = 0.8), then one box seen smaller at the same centre (l >= 1).
  g.Update(Frame(0, {Det(1, "book", {20, 20, 40, 40}), Det(2, "cup", {60, 40, 40, 40})}), {});
  ASSERT_EQ(g.graph().edges.size(), 1u);
  g.Update(Frame(1, {Det(1, "book", {30, 30, 20, 20}), Det(2, "cup", {70, 50, 20, 20})}), {});
  EXPECT_EQ(g.graph().nodes.size(), 2u);
  EXPECT_TRUE(g.graph().edges.empty());
}

TEST(DynamicGraphTest, BadInputIsRejectedAndLeavesTheGraphUnchanged) {
  DynamicGraph g;
  g.Update(Frame(3, {Det(1, "book", {60, 60, 40, 40}), Det(2, "cup", {65, 65, 25, 25})}), {});
  const SceneGraph before = g.graph();
  const std::map<int, int> assignment = g.last_assignment();
  auto expect_rejected = [&](const FrameDetections& f, const std::string& field,
                             std::optional<PushCore> push = std::nullopt) {
    try {
      g.Update(f, {}, push);
      ADD_FAILURE() << "accepted bad input (" << field << ")";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
    EXPECT_EQ(g.graph(), before);
    EXPECT_EQ(g.last_assignment(), assignment);
  };
  expect_rejected(Frame(4, {Det(1, "book", {NAN, 60, 40, 40})}), "bbox");
  expect_rejected(Frame(4, {Det(1, "book", {60, 60, 40, 40}), Det(1, "cup", {0, 0, 5, 5})}),
                  "duplicate");
  expect_rejected(Frame(3, {Det(1, "book", {60, 60, 40, 40})}), "step");
  expect_rejected(Frame(2, {Det(1, "book", {60, 60, 40, 40})}), "step");
  expect_rejected(Frame(4, {Det(1, "book", {60, 60, 40, 40})}, "ep-2"), "episode_id");
  expect_rejected(Frame(4, {Det(1, "", {60, 60, 40, 40})}), "category");
  expect_rejected(Frame(4, {Det(1, "book", {60, 60, 40, 40}, 1.5)}), "visible_fraction");
  expect_rejected(Frame(4, {Det(1, "book", {60, 60, 40, 40})}), "push", Push(28, 0, 0));
  FrameDetections bad_mask = Frame(4, {Det(1, "book", {60, 60, 40, 40})});
  bad_mask.detections[0].mask = graph::Mask{3, 3, std::vector<uint8_t>(9, 1)};
  expect_rejected(bad_mask, "mask");
  // A good frame still goes in afterwards.
  g.Update(Frame(4, {Det(1, "book", {60, 60, 40, 40})}), {});
  EXPECT_EQ(g.graph().step, 4);
}

TEST(DynamicGraphTest, RestoreContinuesIdsAndSteps) {
  DynamicGraph g;
  g.Update(Frame(0, {Det(1, "book", {60, 60, 40, 40}), Det(2, "cup", {150, 150, 25, 25})}), {});
  DynamicGraph restored;
  restored.Restore(g.graph());
  EXPECT_THROW(restored.Update(Frame(0, {}), {}), std::invalid_argument);
  restored.Update(Frame(1, {Det(4, "cup", {150, 150, 25, 25}), Det(5, "ball", {10, 10, 9, 9})}),
                  {});
  EXPECT_EQ(restored.last_assignment().at(4), g.last_assignment().at(2));
  EXPECT_EQ(restored.last_assignment().at(5), 3);  // after the restored ids 1 and 2
  EXPECT_EQ(restored.graph().nodes.size(), 3u);
  // A stored graph that does not hold together is refused.
  SceneGraph broken = g.graph();
  broken.edges.push_back(Edge{1, 42, Relation::kNearby, 0, EdgeSource::kObservedNow});
  EXPECT_THROW(DynamicGraph().Restore(broken), std::invalid_argument);
  broken = g.graph();
  broken.nodes.push_back(broken.nodes[0]);
  EXPECT_THROW(DynamicGraph().Restore(broken), std::invalid_argument);
}

// drop_refuted: a detection the next frame does not repeat where its place shows the same surface
// is dropped (the detector saw something that is not there); one now covered by something
// nearer, one whose place shows the floor (it moved away), one detected at two steps, and one
// in a push's corridor are kept, and without the option nothing is dropped.
graph::Mask BoxMask(const BoxPx& b) {
  graph::Mask m;
  m.width = m.height = kSize;
  m.data.assign(kSize * kSize, 0);
  for (int v = static_cast<int>(b.y); v < static_cast<int>(b.y + b.h); ++v)
    for (int u = static_cast<int>(b.x); u < static_cast<int>(b.x + b.w); ++u)
      m.data[v * kSize + u] = 1;
  return m;
}

Detection MaskedDet(int id, const std::string& category, BoxPx box) {
  Detection d = Det(id, category, box);
  d.mask = BoxMask(box);
  return d;
}

// The floor at 0.95 m, and each box's surface at `z` m.
graph::DepthMap Depth(const std::vector<std::pair<BoxPx, float>>& tops) {
  graph::DepthMap depth;
  depth.width = depth.height = kSize;
  depth.data.assign(kSize * kSize, 0.95f);
  for (const auto& [b, z] : tops)
    for (int v = static_cast<int>(b.y); v < static_cast<int>(b.y + b.h); ++v)
      for (int u = static_cast<int>(b.x); u < static_cast<int>(b.x + b.w); ++u)
        depth.data[v * kSize + u] = z;
  return depth;
}

TEST(DynamicGraphTest, ARefutedDetectionIsDroppedAndAHiddenObjectIsKept) {
  const BoxPx book{20, 60, 40, 40}, key{100, 60, 20, 10}, cup{150, 60, 20, 20},
      pen{100, 150, 30, 6};
  const BoxPx phone{40, 170, 30, 20};
  const graph::DepthMap step0 =
      Depth({{book, 0.92f}, {key, 0.94f}, {cup, 0.90f}, {pen, 0.945f}, {phone, 0.93f}});
  const FrameDetections frame0 =
      Frame(0, {MaskedDet(1, "book", book), MaskedDet(2, "key", key), MaskedDet(3, "cup", cup),
                MaskedDet(4, "pen", pen), MaskedDet(6, "phone", phone)});
  // Step 1 (no push): the key's place shows the same surface and no key; the cup's place is
  // covered by something nearer (a box slid on top); the phone's place shows the floor (it
  // moved away, out of sight); the pen is detected again.
  const BoxPx box_on_cup{145, 55, 30, 30};
  const graph::DepthMap step1 =
      Depth({{book, 0.92f}, {key, 0.94f}, {box_on_cup, 0.86f}, {pen, 0.945f}});
  const FrameDetections frame1 = Frame(
      1, {MaskedDet(1, "book", book), MaskedDet(5, "box", box_on_cup), MaskedDet(4, "pen", pen)});
  // Step 2: the pen (detected at steps 0 and 1) is missed though its place shows: kept.
  const FrameDetections frame2 =
      Frame(2, {MaskedDet(1, "book", book), MaskedDet(5, "box", box_on_cup)});

  DynamicGraphOptions options;
  options.drop_refuted = true;
  DynamicGraph g(options);
  g.Update(frame0, step0);
  const int key_id = g.last_assignment().at(2), cup_id = g.last_assignment().at(3),
            pen_id = g.last_assignment().at(4), phone_id = g.last_assignment().at(6);
  g.Update(frame1, step1);
  EXPECT_NE(g.graph().FindNode(phone_id), nullptr) << "the phone that moved away is forgotten";
  EXPECT_EQ(g.graph().FindNode(key_id), nullptr) << "the refuted key is kept";
  ASSERT_NE(g.graph().FindNode(cup_id), nullptr) << "the covered cup is forgotten";
  EXPECT_FALSE(g.graph().FindNode(cup_id)->visible_now);
  for (const Edge& e : g.graph().edges) {
    EXPECT_NE(e.src, key_id);
    EXPECT_NE(e.dst, key_id);
  }
  g.Update(frame2, step1);
  EXPECT_NE(g.graph().FindNode(pen_id), nullptr) << "a node detected twice is dropped";
  EXPECT_NE(g.graph().FindNode(cup_id), nullptr);

  // Without the option (on by default) every node is kept.
  EXPECT_TRUE(DynamicGraphOptions{}.drop_refuted);
  DynamicGraphOptions keep;
  keep.drop_refuted = false;
  DynamicGraph keep_all(keep);
  keep_all.Update(frame0, step0);
  keep_all.Update(frame1, step1);
  EXPECT_NE(keep_all.graph().FindNode(key_id), nullptr);

  // A push whose corridor crosses the key: it may have moved, so it is kept.
  DynamicGraph pushed(options);
  pushed.Update(frame0, step0);
  pushed.Update(frame1, step1, Push(11, 8, 0));  // from pixel (92, 68) along +u over the key
  EXPECT_NE(pushed.graph().FindNode(key_id), nullptr);
}

// A key on a clock, too thin for the depth step at frame 0, is pushed off: the clock grows by
// only 5 % (the box rule's fifth is not reached) but shows where the key lay, no nearer than the
// key was, so `clock below key` is inferred by the pixel rule, and only by it.
TEST(DynamicGraphTest, ASmallObjectPushedOffALargeOneRevealsWhatItLayOn) {
  const BoxPx clock{60, 60, 60, 60}, key0{80, 80, 20, 8}, key1{140, 80, 20, 8};
  graph::Mask clock0 = BoxMask(clock);
  for (int v = 80; v < 88; ++v)
    for (int u = 80; u < 100; ++u) clock0.data[v * kSize + u] = 0;
  Detection clock_det = Det(1, "clock", clock);
  clock_det.mask = clock0;
  const graph::DepthMap step0 = Depth({{clock, 0.930f}, {key0, 0.928f}});
  const graph::DepthMap step1 = Depth({{clock, 0.930f}, {key1, 0.947f}});
  for (const int reveal_min_px : {16, 0}) {
    DynamicGraphOptions options;
    options.relations.mode = graph::RelationMode::kMask;
    options.reveal_min_px = reveal_min_px;
    DynamicGraph g(options);
    g.Update(Frame(0, {clock_det, MaskedDet(2, "key", key0)}), step0);
    const int clock_id = g.last_assignment().at(1), key_id = g.last_assignment().at(2);
    ASSERT_FALSE(g.graph().IsUnder(clock_id, key_id)) << "related at frame 0 already";
    // From pixel (76, 84) along +u: the key slides off the clock onto the floor.
    g.Update(Frame(1, {MaskedDet(1, "clock", clock), MaskedDet(2, "key", key1)}), step1,
             Push(9, 10, 0));
    ASSERT_EQ(g.last_assignment().at(1), clock_id);
    ASSERT_EQ(g.last_assignment().at(2), key_id);
    if (reveal_min_px > 0) {
      EXPECT_TRUE(
          HasEdge(g.graph(), {clock_id, key_id, Relation::kBelow, 1, EdgeSource::kInferred}));
      EXPECT_TRUE(g.graph().IsUnder(clock_id, key_id));
    } else {
      EXPECT_FALSE(g.graph().IsUnder(clock_id, key_id)) << "the box rule alone inferred it";
    }
  }
  // The same push, but what shows where the key lay is nearer the camera than the key was: not
  // something it lay on.
  DynamicGraphOptions options;
  options.relations.mode = graph::RelationMode::kMask;
  DynamicGraph g(options);
  g.Update(Frame(0, {clock_det, MaskedDet(2, "key", key0)}), step0);
  g.Update(Frame(1, {MaskedDet(1, "clock", clock), MaskedDet(2, "key", key1)}),
           Depth({{clock, 0.930f}, {key0, 0.920f}, {key1, 0.947f}}), Push(9, 10, 0));
  EXPECT_FALSE(g.graph().IsUnder(g.last_assignment().at(1), g.last_assignment().at(2)));
}

// A book seen lying on a cup is pushed off and left beside it: the frame now calls them nearby,
// and "the cup lay under the book" stays beside that as history.
TEST(DynamicGraphTest, AStackPushedApartKeepsItsHistoryBesideNearby) {
  const BoxPx cup{60, 60, 30, 30}, book0{75, 60, 40, 30}, book1{100, 60, 40, 30};
  graph::Mask cup0 = BoxMask(cup);
  for (int v = 60; v < 90; ++v)
    for (int u = 75; u < 90; ++u) cup0.data[v * kSize + u] = 0;
  Detection cup_det = Det(1, "cup", cup, 0.5);  // the book hides half of it
  cup_det.mask = cup0;
  DynamicGraphOptions options;
  options.relations.mode = graph::RelationMode::kMask;
  DynamicGraph g(options);
  g.Update(Frame(0, {cup_det, MaskedDet(2, "book", book0)}), Depth({{cup, 0.93f}, {book0, 0.90f}}));
  const int cup_id = g.last_assignment().at(1), book_id = g.last_assignment().at(2);
  ASSERT_TRUE(HasEdge(g.graph(), {book_id, cup_id, Relation::kAbove, 0, EdgeSource::kObservedNow}));
  // From pixel (68, 76) along +u: the book slides 25 px and lies beside the cup.
  g.Update(Frame(1, {MaskedDet(1, "cup", cup), MaskedDet(2, "book", book1)}),
           Depth({{cup, 0.93f}, {book1, 0.93f}}), Push(8, 9, 0));
  ASSERT_EQ(g.last_assignment().at(2), book_id);
  EXPECT_TRUE(
      HasEdge(g.graph(), {book_id, cup_id, Relation::kAbove, 0, EdgeSource::kObservedEarlier}));
  EXPECT_TRUE(
      HasEdge(g.graph(), {cup_id, book_id, Relation::kNearby, 1, EdgeSource::kObservedNow}));
  EXPECT_TRUE(g.graph().IsUnder(cup_id, book_id));
}

}  // namespace
}  // namespace mqa::graph_store
