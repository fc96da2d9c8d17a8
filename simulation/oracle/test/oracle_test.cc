#include "simulation/oracle/oracle.h"

#include <gtest/gtest.h>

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
