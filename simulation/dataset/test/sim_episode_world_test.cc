#include "simulation/dataset/sim_episode_world.h"

#include <gtest/gtest.h>

#include <map>

#include "simulation/dataset/make_episode_world.h"
#include "simulation/dataset/test/sim_truth_expectations.h"
#include "simulation/oracle/footprint.h"
#include "simulation/questions/question.h"

namespace mqa::dataset {
namespace {

constexpr uint64_t kSeed = 5;

using namespace mqa::dataset::testing;  // NOLINT(build/namespaces): shared test helpers

TEST(SimEpisodeWorldTest, ObservationIsTheWorldsGroundTruth) {
  SimEpisodeWorld world;
  EXPECT_EQ(world.BackendName(), "sim");
  world.Reset(kSeed, Difficulty::kEasy);
  EXPECT_TRUE(world.last_reset().settled);
  const oracle::Observation obs = world.Observe();
  ExpectSameTruth(obs.truth, ReferenceTruth(kSeed, sim::Difficulty::kEasy));
  EXPECT_GE(obs.truth.objects.size(), 8u);
  EXPECT_EQ(obs.footprints.size(), obs.truth.objects.size());
  const Frame& f = world.LastFrame();
  EXPECT_EQ(f.rgb.type(), CV_8UC3);
  EXPECT_EQ(f.depth_m.type(), CV_32FC1);
  ExpectFrameMatchesTruth(f.ids, obs.truth);
  // Depth: the camera is 1 m above the floor; objects are nearer.
  double lo = 10, hi = 0;
  for (int v = 40; v < 184; ++v) {
    for (int u = 40; u < 184; ++u) {
      const float z = f.depth_m.at<float>(v, u);
      ASSERT_GT(z, 0.5f);
      lo = std::min(lo, double(z));
      hi = std::max(hi, double(z));
    }
  }
  EXPECT_NEAR(hi, 1.0, 0.01);
  EXPECT_LT(lo, 0.99);
}

TEST(SimEpisodeWorldTest, PushMovesAnObjectAndRestoreBringsTheSceneBack) {
  SimEpisodeWorld world;
  world.Reset(kSeed, Difficulty::kEasy);
  world.SaveState();
  const oracle::Observation before = world.Observe();
  const cv::Mat ids_before = world.LastFrame().ids.clone();
  // The most visible object, pushed from behind (the oracle's convention: the tool starts
  // at the cell centre, 6 px behind the footprint, and travels 56 px).
  const sim::ObjectTruth* best = &before.truth.objects[0];
  for (const auto& o : before.truth.objects)
    if (o.visible_pixels > best->visible_pixels) best = &o;
  const oracle::Footprint* foot = nullptr;
  for (const auto& fp : before.footprints)
    if (fp.id == best->id) foot = &fp;
  ASSERT_NE(foot, nullptr);
  bool moved = false;
  for (int d = 0; d < 8 && !moved; ++d) {
    const Eigen::Vector2d u = oracle::DirectionPx(d);
    const Eigen::Vector2d start = foot->Centroid() - (foot->Support(u) + 6.0) * u;
    oracle::PushAction a{int(std::lround((start.x() - 4) / 8)),
                         int(std::lround((start.y() - 4) / 8)), d, false};
    if (a.grid_x < 0 || a.grid_x > 27 || a.grid_y < 0 || a.grid_y > 27) continue;
    const oracle::PushResult r = world.Push(a);
    if (!r.accepted) {
      EXPECT_FALSE(r.reason.empty());
      continue;
    }
    moved = std::count(r.moved.begin(), r.moved.end(), best->id) > 0;
    if (!moved) world.RestoreState();
  }
  ASSERT_TRUE(moved);
  const oracle::Observation after = world.Observe();
  const sim::ObjectTruth* o = after.truth.FindObject(best->id);
  ASSERT_NE(o, nullptr);
  EXPECT_GT((o->X_WO.translation() - best->X_WO.translation()).head<2>().norm(), 0.01);
  ExpectFrameMatchesTruth(world.LastFrame().ids, after.truth);

  world.RestoreState();
  const oracle::Observation restored = world.Observe();
  ExpectSameTruth(restored.truth, before.truth);
  EXPECT_EQ(cv::countNonZero(world.LastFrame().ids != ids_before), 0);
  // A stop is accepted and moves nothing.
  const oracle::PushResult stop = world.Push({0, 0, 0, true});
  EXPECT_TRUE(stop.accepted);
  EXPECT_TRUE(stop.moved.empty());
}

// A hard scene with a mostly hidden object (the only one of its category, visible fraction
// 0.05..0.4, under one or two others): the oracle tries pushes from a checkpoint and the pushes it
// takes raise the object's visible fraction; the checkpoint leaves the saved state alone.
TEST(SimEpisodeWorldTest, OraclePushesUncoverAHiddenObjectInAHardScene) {
  SimEpisodeWorld world;
  ASSERT_TRUE(world.CanCheckpoint());
  for (uint64_t seed = 1; seed < 20; ++seed) {
    world.Reset(seed, Difficulty::kHard);
    world.SaveState();
    const oracle::Observation first = world.Observe();
    const sim::ObjectTruth* hidden = nullptr;
    for (const auto& o : first.truth.objects) {
      if (o.alone_pixels > 200 && o.visible_fraction > 0.05 && o.visible_fraction < 0.4 &&
          !o.occluders.empty() && o.occluders.size() <= 2 &&
          questions::InstancesOf(first.truth, o.category).size() == 1) {
        hidden = &o;
        break;
      }
    }
    if (hidden == nullptr) continue;
    const int id = hidden->id;
    const double vf0 = hidden->visible_fraction;
    oracle::OracleOptions options;
    options.max_steps = 2;
    options.trials_per_step = 8;  // enough here, and a quarter of the default's time
    const oracle::OracleEpisode ep =
        oracle::RunOracle({questions::QuestionType::kExist, hidden->category, ""}, world, options);
    ASSERT_GE(ep.steps.size(), 1u) << "seed " << seed;
    EXPECT_LE(ep.steps[0].trials, options.trials_per_step);
    const sim::ObjectTruth* last = ep.observations.back().truth.FindObject(id);
    ASSERT_NE(last, nullptr);
    EXPECT_GT(last->visible_fraction, vf0) << "seed " << seed << " object " << id;
    // The frames of the episode are the world's (the trials happened before the real push).
    ExpectFrameMatchesTruth(world.LastFrame().ids, ep.observations.back().truth);
    world.RestoreState();
    ExpectSameTruth(world.Observe().truth, first.truth);
    return;
  }
  FAIL() << "no hard scene with a hidden object in seeds 1..19";
}

TEST(SimEpisodeWorldTest, FactoryNamesTheBackends) {
  const std::vector<std::string> categories = {
      "book",     "bottle", "calculator", "can", "clock", "cup",      "eraser",      "key",
      "keyboard", "mouse",  "notebook",   "pen", "phone", "scissors", "screwdriver", "wallet"};
  EXPECT_EQ(MakeEpisodeWorld("sim", categories)->BackendName(), "sim");
  EXPECT_EQ(MakeEpisodeWorld("toy-test", categories)->BackendName(), "toy-test");
  EXPECT_THROW(MakeEpisodeWorld("toy", categories), std::invalid_argument);
  EXPECT_THROW(MakeEpisodeWorld("sim", {"book"}), std::invalid_argument);
}

}  // namespace
}  // namespace mqa::dataset
