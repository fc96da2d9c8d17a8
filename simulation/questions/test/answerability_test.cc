#include "simulation/questions/answerability.h"

#include <gtest/gtest.h>

#include "simulation/questions/test/scene_builder.h"

namespace mqa::questions {
namespace {

using testing::SceneBuilder;

TEST(AnswerabilityTest, SeenThreshold) {
  SceneBuilder b;
  b.Add("pen", 0.5);
  b.Add("pen", 0.49);
  b.Add("pen", 0.0);
  EXPECT_EQ(SeenInFrame(b.truth()), std::vector<int>{1});
  EXPECT_EQ(SeenInFrame(b.truth(), 0.4), (std::vector<int>{1, 2}));
}

TEST(AnswerabilityTest, ExistYesNeedsOneInstanceNoIsImmediate) {
  SceneBuilder b;
  const int clock = b.Add("clock");
  const int key1 = b.Add("key", 0.0, {clock});
  b.Add("key", 0.2, {clock});
  b.Stack(clock, key1).Stack(clock, 3);
  SeenHistory seen;
  seen.Add(b.truth());
  const Program key{QuestionType::kExist, "key", ""};
  EXPECT_FALSE(IsAnswerable(key, b.truth(), seen));
  EXPECT_EQ(MissingEvidence(key, b.truth(), seen), (std::vector<int>{2, 3}));
  EXPECT_TRUE(IsAnswerable({QuestionType::kExist, "pen", ""}, b.truth(), seen));
  // The clock is pushed away: key 3 shows.
  SceneBuilder after = b;
  after.object(3).visible_fraction = 0.9;
  seen.Add(after.truth());
  EXPECT_TRUE(IsAnswerable(key, b.truth(), seen));
  EXPECT_FALSE(IsAnswerable({QuestionType::kCount, "key", ""}, b.truth(), seen));
}

TEST(AnswerabilityTest, SeenIsCumulative) {
  SceneBuilder b;
  b.Add("pen", 0.9);
  b.Add("pen", 0.1);
  SeenHistory seen;
  seen.Add(b.truth());
  SceneBuilder later = b;  // the first pen is now covered, the second shows
  later.object(1).visible_fraction = 0.0;
  later.object(2).visible_fraction = 1.0;
  seen.Add(later.truth());
  EXPECT_TRUE(IsAnswerable({QuestionType::kCount, "pen", ""}, b.truth(), seen));
}

TEST(AnswerabilityTest, SpatialNeedsOnlyStackedObjects) {
  SceneBuilder b;
  const int notebook = b.Add("notebook");
  const int pen_under = b.Add("pen", 0.2, {notebook});
  b.Add("pen", 0.0, {});  // a pen far away, hidden under something else
  b.Stack(notebook, pen_under);
  SeenHistory seen;
  seen.Add(b.truth());
  const Program q{QuestionType::kSpatialYesNo, "pen", "notebook"};
  EXPECT_EQ(RequiredEvidence(q, b.truth()).ids, (std::vector<int>{1, 2}));
  EXPECT_FALSE(IsAnswerable(q, b.truth(), seen));
  EXPECT_TRUE(IsAnswerable({QuestionType::kSpatialYesNo, "cup", "notebook"}, b.truth(), seen));
  const Program what{QuestionType::kSpatialWhat, "notebook", ""};
  EXPECT_FALSE(IsAnswerable(what, b.truth(), seen));
  SceneBuilder after = b;
  after.object(pen_under).visible_fraction = 1.0;
  seen.Add(after.truth());
  EXPECT_TRUE(IsAnswerable(q, b.truth(), seen));
  EXPECT_TRUE(IsAnswerable(what, b.truth(), seen));
}

TEST(AnswerabilityTest, OutOfViewIsNeverSeen) {
  SceneBuilder b;
  b.Add("pen", 1.0);
  b.object(1).alone_pixels = 0;
  EXPECT_TRUE(SeenInFrame(b.truth()).empty());
}

}  // namespace
}  // namespace mqa::questions
