#include "simulation/oracle/oracle.h"

#include <gtest/gtest.h>

#include <cstdlib>

#include "simulation/dataset/toy_world.h"

namespace mqa::oracle {
namespace {

using dataset::ToyObject;
using dataset::ToyWorld;
using questions::Program;
using questions::QuestionType;

ToyObject Obj(int id, const std::string& cat, double u, double v, double hu, double hv, int layer) {
  ToyObject o;
  o.id = id, o.category = cat, o.u = u, o.v = v, o.hu = hu, o.hv = hv, o.layer = layer;
  return o;
}

// A key hidden under a notebook, a pen in the open, a clock covering half of a cup.
ToyWorld HiddenKeyWorld() {
  ToyWorld w({"key", "notebook", "pen", "clock", "cup"});
  w.SetObjects({Obj(1, "key", 80, 80, 10, 5, 0), Obj(2, "notebook", 82, 82, 25, 18, 1),
                Obj(3, "pen", 160, 160, 15, 3, 0), Obj(4, "cup", 150, 70, 10, 10, 0),
                Obj(5, "clock", 150, 60, 12, 12, 1)});
  return w;
}

TEST(OracleTest, NothingHiddenNoAction) {
  ToyWorld w = HiddenKeyWorld();
  for (const Program& p : {Program{QuestionType::kExist, "pen", ""},
                           Program{QuestionType::kExist, "scissors", ""},  // absent
                           Program{QuestionType::kCount, "pen", ""},
                           Program{QuestionType::kSpatialYesNo, "pen", "clock"},  // unrelated
                           Program{QuestionType::kSpatialWhat, "pen", ""}}) {
    const OracleEpisode ep = RunOracle(p, w);
    EXPECT_TRUE(ep.steps.empty()) << p.Key();
    ASSERT_EQ(ep.actions.size(), 1u);
    EXPECT_TRUE(ep.actions[0].stop);
    EXPECT_TRUE(ep.answerable);
    EXPECT_EQ(ep.stop_reason, "answerable");
  }
}

TEST(OracleTest, PushesTheOccluderOffAHiddenObject) {
  for (const Program& p :
       {Program{QuestionType::kExist, "key", ""}, Program{QuestionType::kCount, "key", ""},
        Program{QuestionType::kSpatialYesNo, "key", "notebook"},
        Program{QuestionType::kSpatialWhat, "notebook", ""}}) {
    ToyWorld w = HiddenKeyWorld();
    const OracleEpisode ep = RunOracle(p, w);
    EXPECT_TRUE(ep.answerable) << p.Key();
    ASSERT_GE(ep.steps.size(), 1u);
    EXPECT_LE(ep.steps.size(), 5u);
    EXPECT_EQ(ep.steps[0].plan.occluder, 2);
    EXPECT_EQ(ep.steps[0].plan.target, 1);
    EXPECT_TRUE(ep.steps[0].occluder_moved);
    EXPECT_TRUE(ep.actions.back().stop);
    EXPECT_EQ(ep.observations.size(), ep.steps.size() + 1);
  }
}

TEST(OracleTest, CountRevealsEveryInstance) {
  ToyWorld w({"key", "notebook", "clock"});
  w.SetObjects({Obj(1, "key", 70, 70, 8, 4, 0), Obj(2, "notebook", 72, 72, 22, 16, 1),
                Obj(3, "key", 150, 150, 8, 4, 0), Obj(4, "clock", 150, 150, 14, 14, 1)});
  const OracleEpisode ep = RunOracle({QuestionType::kCount, "key", ""}, w);
  EXPECT_TRUE(ep.answerable);
  EXPECT_GE(ep.steps.size(), 2u);
  const OracleEpisode exist = RunOracle({QuestionType::kExist, "key", ""}, w);
  EXPECT_EQ(exist.steps.size(), 0u);  // the first count push already showed a key
}

TEST(OracleTest, ReplansWhenAPushIsRefused) {
  // The occluder sits against the left wall: pushes starting outside the bin are refused.
  ToyWorld w({"key", "notebook"});
  const double lo = BinLoPx();
  w.SetObjects({Obj(1, "key", lo + 12, 110, 8, 4, 0), Obj(2, "notebook", lo + 14, 110, 13, 20, 1)});
  const OracleEpisode ep = RunOracle({QuestionType::kExist, "key", ""}, w);
  EXPECT_TRUE(ep.answerable);
  EXPECT_LE(ep.steps.size(), 5u);
}

// The cells around the start the oracle picks when every cell is reachable.
std::set<std::pair<int, int>> AroundFirstPush(const Program& p) {
  ToyWorld w = HiddenKeyWorld();
  const OracleEpisode free_ep = RunOracle(p, w);
  EXPECT_GE(free_ep.steps.size(), 1u);
  std::set<std::pair<int, int>> cells;
  if (free_ep.steps.empty()) return cells;
  const PushAction& a = free_ep.steps[0].plan.action;
  for (int dx = -1; dx <= 1; ++dx) {
    for (int dy = -1; dy <= 1; ++dy) cells.insert({a.grid_x + dx, a.grid_y + dy});
  }
  return cells;
}

TEST(OracleTest, RefusedPushesCostNoStep) {
  const Program p{QuestionType::kExist, "key", ""};
  const std::set<std::pair<int, int>> blocked = AroundFirstPush(p);
  for (const int trials : {0, 8}) {  // geometric only, and with lookahead
    ToyWorld w = HiddenKeyWorld();
    w.SetUnreachable(blocked, /*predict=*/false);
    OracleOptions o;
    o.trials_per_step = trials;
    const OracleEpisode ep = RunOracle(p, w, o);
    EXPECT_TRUE(ep.answerable) << trials;
    EXPECT_GE(ep.refused, 1) << trials;
    for (const OracleStep& st : ep.steps) {
      EXPECT_TRUE(st.result.accepted) << trials;
      EXPECT_EQ(blocked.count({st.plan.action.grid_x, st.plan.action.grid_y}), 0u) << trials;
    }
    EXPECT_EQ(ep.actions.size(), ep.steps.size() + 1);
    EXPECT_EQ(ep.observations.size(), ep.steps.size() + 1);
  }
}

TEST(OracleTest, PredictedRefusalsAreNeverTried) {
  const Program p{QuestionType::kExist, "key", ""};
  const std::set<std::pair<int, int>> blocked = AroundFirstPush(p);
  for (const int trials : {0, 8}) {
    ToyWorld w = HiddenKeyWorld();
    w.SetUnreachable(blocked, /*predict=*/true);
    OracleOptions o;
    o.trials_per_step = trials;
    const OracleEpisode ep = RunOracle(p, w, o);
    EXPECT_TRUE(ep.answerable) << trials;
    EXPECT_EQ(ep.refused, 0) << trials;
    ASSERT_GE(ep.steps.size(), 1u);
    EXPECT_GE(ep.steps[0].unreachable, 1) << trials;
  }
}

TEST(OracleTest, LooksPastAnObjectWhosePushesAreAllRefused) {
  // Two hidden keys: the one under the notebook alone comes first (fewest occluders), but every
  // start around it is out of reach; the one under the clock and the cup can be reached.
  ToyWorld w({"key", "notebook", "clock", "cup"});
  w.SetObjects({Obj(1, "key", 70, 70, 8, 4, 0), Obj(2, "notebook", 72, 72, 22, 16, 1),
                Obj(3, "key", 150, 150, 8, 4, 0), Obj(4, "clock", 146, 150, 10, 10, 1),
                Obj(5, "cup", 156, 150, 10, 10, 1)});
  std::set<std::pair<int, int>> blocked;  // +-7 cells (56 px) around the first key
  for (int gx = 0; gx < kGridCells; ++gx) {
    for (int gy = 0; gy < kGridCells; ++gy) {
      if (std::abs(gx * kCellPx + 4 - 70) <= 56 && std::abs(gy * kCellPx + 4 - 70) <= 56) {
        blocked.insert({gx, gy});
      }
    }
  }
  w.SetUnreachable(blocked, /*predict=*/true);
  for (const int trials : {0, 8}) {
    ToyWorld world = w;
    OracleOptions o;
    o.trials_per_step = trials;
    const OracleEpisode ep = RunOracle({QuestionType::kExist, "key", ""}, world, o);
    EXPECT_TRUE(ep.answerable) << trials;
    EXPECT_EQ(ep.refused, 0) << trials;
    ASSERT_GE(ep.steps.size(), 1u) << trials;
    EXPECT_EQ(ep.steps[0].plan.target, 3) << trials;
    EXPECT_GT(ep.steps[0].unreachable, 32) << trials;  // past the first key's whole pool
  }
}

TEST(OracleTest, SpatialWhatRevealsWhereTheReferenceLay) {
  // "What is under the notebook?" (the key): the notebook is pushed off the key, which stays.
  ToyWorld w = HiddenKeyWorld();
  const Program p{QuestionType::kSpatialWhat, "notebook", ""};
  const OracleEpisode ep = RunOracle(p, w);
  ASSERT_TRUE(ep.answerable);
  questions::SeenHistory seen;
  for (const Observation& o : ep.observations) seen.Add(o.truth);
  EXPECT_TRUE(seen.RelationObserved(1, 2));
  EXPECT_TRUE(questions::UndersideEstablished(ep.observations[0].truth, seen, 2));
}

TEST(OracleTest, StopsAtMaxSteps) {
  ToyWorld w = HiddenKeyWorld();
  OracleOptions o;
  o.max_steps = 0;
  const OracleEpisode ep = RunOracle({QuestionType::kExist, "key", ""}, w, o);
  EXPECT_FALSE(ep.answerable);
  EXPECT_EQ(ep.stop_reason, "max_steps");
  EXPECT_EQ(ep.actions.size(), 1u);
}

TEST(OracleTest, RandomHardScenesBecomeAnswerable) {
  ToyWorld w({"key", "notebook", "pen", "clock", "cup", "book", "mouse"});
  int answerable = 0, total = 0, pushes = 0;
  for (uint64_t seed = 0; seed < 20; ++seed) {
    w.Reset(seed, dataset::Difficulty::kHard);
    for (const char* c : {"key", "pen", "book"}) {
      w.RestoreState();
      const OracleEpisode ep = RunOracle({QuestionType::kCount, c, ""}, w);
      answerable += ep.answerable;
      pushes += static_cast<int>(ep.steps.size());
      ++total;
    }
  }
  EXPECT_GE(answerable, total * 8 / 10);
  EXPECT_GT(pushes, 0);
}

}  // namespace
}  // namespace mqa::oracle
