#include "components/planner/learned/episode_reader.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "components/planner/learned/imitation_metrics.h"
#include "components/planner/learned/test/synthetic_episodes.h"
#include "components/planner/learned/vocabulary.h"
#include "simulation/dataset/test/write_split.h"

namespace mqa::planner::learned {
namespace {
namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::string Tmp(const std::string& name) {
  return testing::FreshDir("planner_episodes_test", name);
}
using testing::ErrorOf;

TEST(EpisodeReaderTest, ReadsTheToyTestDatasetOfTheGenerator) {
  const std::string dir = Tmp("toy") + "/data";
  // What `mqa dataset generate --split train --difficulty easy --scenes 4
  // --questions-per-scene 2 --seed 3 --backend toy-test` writes.
  ASSERT_EQ(dataset::testing::WriteSplit(dir, dataset::Split::kTrain, dataset::Difficulty::kEasy, 4,
                                         2, 3),
            8);
  const auto eps = ReadPlannerEpisodes(dir);
  ASSERT_EQ(eps.size(), 8u);
  std::set<std::string> scenes;
  for (const auto& e : eps) {
    scenes.insert(e.scene_key);
    EXPECT_FALSE(e.question_text.empty());
    ASSERT_FALSE(e.actions.empty());
    EXPECT_TRUE(e.actions.back().stop);
    for (size_t k = 0; k + 1 < e.actions.size(); ++k) EXPECT_FALSE(e.actions[k].stop);
    EXPECT_EQ(e.rgb_paths.size(), e.actions.size());
    const auto f = LoadFrameFeatures(e.rgb_paths[0], e.depth_paths[0], 56);
    ASSERT_EQ(f.size(), 4u * 56 * 56);
    for (float v : f) {
      EXPECT_GE(v, -0.5f);
      EXPECT_LE(v, 5.0f);
    }
  }
  EXPECT_EQ(scenes.size(), 4u);
  EXPECT_EQ(eps[0].id, "s000000_q0");  // sorted
  // The ground-truth backend's boxes of every frame, and the program's arguments.
  for (const auto& e : eps) {
    EXPECT_FALSE(e.question_a.empty()) << e.id;
    ASSERT_EQ(e.boxes.size(), e.rgb_paths.size()) << e.id;
    ASSERT_FALSE(e.boxes[0].empty()) << e.id;
    for (const SeenBox& b : e.boxes[0]) {
      EXPECT_FALSE(b.category.empty());
      EXPECT_GT(b.w, 0);
      EXPECT_GT(b.visible_fraction, 0.0);
      EXPECT_LE(b.visible_fraction, 1.0);
    }
  }
}

TEST(QuestionChannelsTest, BoxesOfTheQuestionsObjectsAndWhereThingsAreCovered) {
  // A half-visible pen at pixels [8, 24) x [16, 20), a fully visible notebook, a clock a
  // quarter visible; at size 28 one feature pixel is 8 image pixels.
  const std::vector<SeenBox> boxes = {{"pen", 8, 16, 16, 4, 0.5},
                                      {"notebook", 160, 160, 32, 24, 1.0},
                                      {"clock", 100, 0, 8, 8, 0.25}};
  const auto q = QuestionChannels(boxes, "pen", "notebook", 224, 28);
  ASSERT_EQ(q.size(), 3u * 28 * 28);
  const size_t plane = 28 * 28;
  auto at = [&](int ch, int r, int c) { return q[ch * plane + static_cast<size_t>(r) * 28 + c]; };
  EXPECT_FLOAT_EQ(at(0, 2, 1), 0.5f);  // the pen's box, its visible fraction
  EXPECT_FLOAT_EQ(at(0, 2, 2), 0.5f);
  EXPECT_FLOAT_EQ(at(0, 2, 3), 0.0f);  // beyond it
  EXPECT_FLOAT_EQ(at(0, 20, 20), 0.0f);
  EXPECT_FLOAT_EQ(at(1, 20, 20), 1.0f);  // the notebook is the second object
  EXPECT_FLOAT_EQ(at(1, 2, 1), 0.0f);
  EXPECT_FLOAT_EQ(at(2, 2, 1), 0.5f);    // covered: 1 - visible fraction
  EXPECT_FLOAT_EQ(at(2, 20, 20), 0.0f);  // the notebook is not covered
  EXPECT_FLOAT_EQ(at(2, 0, 12), 0.75f);
  // No second object: its channel stays empty; an unknown category marks nothing of its own.
  const auto e = QuestionChannels(boxes, "key", "", 224, 28);
  for (size_t i = 0; i < 2 * plane; ++i) ASSERT_EQ(e[i], 0.0f) << i;
  EXPECT_FLOAT_EQ(e[2 * plane + 2 * 28 + 1], 0.5f);
  EXPECT_THROW(QuestionChannels(boxes, "pen", "", 224, 0), std::invalid_argument);
}

TEST(EpisodeReaderTest, FeaturesAreChannelMajorRgbThenHeight) {
  const std::string dir = Tmp("synthetic");
  testing::WriteSyntheticDataset(dir, 1, 5);
  const auto eps = ReadPlannerEpisodes(dir);
  ASSERT_EQ(eps.size(), 1u);
  const auto& a = eps[0].actions[0];
  const auto f = LoadFrameFeatures(eps[0].rgb_paths[0], eps[0].depth_paths[0], 28);
  // The square is centred on the pushed cell: one cell is one feature pixel at size 28.
  const size_t plane = 28 * 28, at = static_cast<size_t>(a.grid_y) * 28 + a.grid_x;
  EXPECT_NEAR(f[0 * plane + at], 250 / 255.0 - 0.5, 1e-3);  // R (written as BGR 40,200,250)
  EXPECT_NEAR(f[2 * plane + at], 40 / 255.0 - 0.5, 1e-3);   // B
  EXPECT_NEAR(f[3 * plane + at], 0.5, 1e-3);                // 0.1 m above the floor x 5
  EXPECT_NEAR(f[3 * plane + 0], 0.0, 1e-6);                 // the floor
}

TEST(EpisodeReaderTest, BadInputGivesClearErrors) {
  const std::string empty = Tmp("empty");
  EXPECT_THAT(ErrorOf<std::invalid_argument>([&] { ReadPlannerEpisodes(empty); }),
              HasSubstr("holds no episode"));
  EXPECT_THAT(ErrorOf<std::invalid_argument>([&] { ReadPlannerEpisodes(empty + "/nope"); }),
              HasSubstr("is not a directory"));
  EXPECT_THAT(
      ErrorOf<std::invalid_argument>([&] { ReadPlannerEpisodes(std::vector<std::string>{}); }),
      HasSubstr("--data"));
  const std::string bad = Tmp("corrupt");
  fs::create_directories(bad + "/episodes/s000000_q0");
  std::ofstream(bad + "/episodes/s000000_q0/episode.json") << "{ not json";
  EXPECT_THAT(ErrorOf<std::runtime_error>([&] { ReadPlannerEpisodes(bad); }),
              HasSubstr("s000000_q0/episode.json"));
  EXPECT_THAT(ErrorOf<std::runtime_error>(
                  [&] { LoadFrameFeatures(bad + "/rgb_0.png", bad + "/depth_0.png", 56); }),
              HasSubstr("rgb_0.png"));
}

TEST(EpisodeReaderTest, SplitCommaList) {
  EXPECT_EQ(SplitCommaList("a,b,,c"), (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_EQ(SplitCommaList("a"), (std::vector<std::string>{"a"}));
  EXPECT_TRUE(SplitCommaList("").empty());
}

TEST(VocabularyTest, TokenizesBuildsAndEncodes) {
  EXPECT_EQ(Tokenize("Is there a Pen under the notebook?"),
            (std::vector<std::string>{"is", "there", "a", "pen", "under", "the", "notebook", "?"}));
  const Vocabulary v = Vocabulary::Build({"How many pens?", "Is there a key?"});
  EXPECT_EQ(v.words()[0], "<pad>");
  EXPECT_EQ(v.words()[1], "<unk>");
  EXPECT_EQ(v.size(), 2 + 8);  // ? a how is key many pens there
  EXPECT_EQ(v.Id("zebra"), Vocabulary::kUnknown);
  EXPECT_NE(v.Id("key"), Vocabulary::kUnknown);
  EXPECT_EQ(v.Encode("How many zebras?").size(), 4u);
  EXPECT_EQ(v.Encode(""), std::vector<int>{Vocabulary::kUnknown});
  EXPECT_EQ(Vocabulary::FromWords(v.words()).words(), v.words());
  EXPECT_THROW(Vocabulary::FromWords({"a", "b"}), std::invalid_argument);
  EXPECT_THROW(Vocabulary::FromWords({"<pad>", "<unk>", "b", "a"}), std::invalid_argument);
}

TEST(ImitationMetricsTest, PaperDefinitions) {
  EXPECT_DOUBLE_EQ(DistanceError(0, 0, 3, 4), 40.0 / 224.0);
  EXPECT_DOUBLE_EQ(DistanceError(5, 5, 5, 5), 0.0);
  EXPECT_DOUBLE_EQ(AngleError(0, 4), 1.0);
  EXPECT_DOUBLE_EQ(AngleError(1, 7), 0.5);
  EXPECT_DOUBLE_EQ(AngleError(7, 0), 0.25);
  EXPECT_DOUBLE_EQ(AngleError(3, 3), 0.0);
  ImitationMetrics m;
  PlannerAction push{10, 10, 2, false}, stop{0, 0, 0, true};
  m.Add(push, 10, 13, 6, true);   // predicted a stop where the oracle pushes
  m.Add(stop, 1, 1, 1, true);     // right stop; no distance or angle
  m.Add(push, 10, 10, 2, false);  // exact
  EXPECT_EQ(m.steps, 3);
  EXPECT_EQ(m.push_steps, 2);
  EXPECT_DOUBLE_EQ(m.dis_e(), (24.0 / 224.0) / 2);
  EXPECT_DOUBLE_EQ(m.a_e(), 0.5);
  EXPECT_DOUBLE_EQ(m.stop_accuracy(), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(m.direction_accuracy(), 0.5);
  EXPECT_DOUBLE_EQ(m.cell_accuracy(), 0.5);
}

}  // namespace
}  // namespace mqa::planner::learned
