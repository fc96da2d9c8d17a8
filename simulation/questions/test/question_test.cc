#include "simulation/questions/question.h"

#include <gtest/gtest.h>

#include "simulation/questions/test/scene_builder.h"

namespace mqa::questions {
namespace {

using testing::SceneBuilder;

// pen1 visible; pen2 hidden under the notebook; key hidden under the clock;
// eraser beside the clock.
struct Scene {
  SceneBuilder b;
  int pen1, pen2, notebook, key, clock, eraser;
  Scene() {
    pen1 = b.Add("pen");
    notebook = b.Add("notebook");
    pen2 = b.Add("pen", 0.1, {notebook});
    clock = b.Add("clock");
    key = b.Add("key", 0.0, {clock});
    eraser = b.Add("eraser");
    b.Stack(notebook, pen2).Stack(clock, key).Near(clock, eraser);
  }
};

std::string Answer(const Scene& s, QuestionType t, const std::string& a,
                   const std::string& b = "") {
  return ComputeAnswer({t, a, b}, s.b.truth());
}

TEST(QuestionTest, ExistCountsHiddenObjects) {
  Scene s;
  EXPECT_EQ(Answer(s, QuestionType::kExist, "key"), "yes");  // fully hidden
  EXPECT_EQ(Answer(s, QuestionType::kExist, "pen"), "yes");
  EXPECT_EQ(Answer(s, QuestionType::kExist, "scissors"), "no");
}

TEST(QuestionTest, CountIncludesHidden) {
  Scene s;
  EXPECT_EQ(Answer(s, QuestionType::kCount, "pen"), "2");
  EXPECT_EQ(Answer(s, QuestionType::kCount, "key"), "1");
  EXPECT_EQ(Answer(s, QuestionType::kCount, "bottle"), "0");
}

TEST(QuestionTest, SpatialYesNoUsesThreeDRelations) {
  Scene s;
  EXPECT_EQ(Answer(s, QuestionType::kSpatialYesNo, "pen", "notebook"), "yes");
  EXPECT_EQ(Answer(s, QuestionType::kSpatialYesNo, "key", "clock"), "yes");
  EXPECT_EQ(Answer(s, QuestionType::kSpatialYesNo, "clock", "key"), "no");     // clock is on top
  EXPECT_EQ(Answer(s, QuestionType::kSpatialYesNo, "eraser", "clock"), "no");  // only nearby
  EXPECT_EQ(Answer(s, QuestionType::kSpatialYesNo, "bottle", "clock"), "no");  // absent A
  EXPECT_THROW(Answer(s, QuestionType::kSpatialYesNo, "pen", "bottle"), std::invalid_argument);
}

TEST(QuestionTest, SpatialWhat) {
  Scene s;
  EXPECT_EQ(Answer(s, QuestionType::kSpatialWhat, "clock"), "key");
  EXPECT_EQ(Answer(s, QuestionType::kSpatialWhat, "notebook"), "pen");
  EXPECT_EQ(Answer(s, QuestionType::kSpatialWhat, "eraser"), "nothing");
  EXPECT_THROW(Answer(s, QuestionType::kSpatialWhat, "bottle"), std::invalid_argument);
}

TEST(QuestionTest, RelationListedOneWayIsEnough) {
  SceneBuilder b;
  const int cup = b.Add("cup");
  const int pen = b.Add("pen");
  sim::FrameTruth t = b.truth();
  t.relations.push_back({pen, cup, sim::Relation::kBelow});
  EXPECT_TRUE(IsUnder(t, pen, cup));
  EXPECT_FALSE(IsUnder(t, cup, pen));
  EXPECT_EQ(ObjectsUnder(t, cup), std::vector<int>{pen});
}

TEST(QuestionTest, WellPosed) {
  Scene s;
  const sim::FrameTruth& t = s.b.truth();
  EXPECT_TRUE(IsWellPosed({QuestionType::kExist, "bottle", ""}, t));
  EXPECT_TRUE(IsWellPosed({QuestionType::kSpatialYesNo, "pen", "clock"}, t));
  EXPECT_FALSE(
      IsWellPosed({QuestionType::kSpatialYesNo, "clock", "pen"}, t));  // two pens: "the pen"
  EXPECT_FALSE(IsWellPosed({QuestionType::kSpatialYesNo, "clock", "clock"}, t));
  EXPECT_FALSE(IsWellPosed({QuestionType::kSpatialWhat, "bottle", ""}, t));
  EXPECT_TRUE(IsWellPosed({QuestionType::kSpatialWhat, "clock", ""}, t));
}

TEST(QuestionTest, TypeNamesRoundTrip) {
  for (const QuestionType t : kAllQuestionTypes) EXPECT_EQ(ParseTypeName(TypeName(t)), t);
  EXPECT_THROW(ParseTypeName("WHERE"), std::invalid_argument);
  EXPECT_EQ((Program{QuestionType::kSpatialYesNo, "pen", "clock"}).Key(),
            "SPATIAL_YESNO(pen,clock)");
}

}  // namespace
}  // namespace mqa::questions
