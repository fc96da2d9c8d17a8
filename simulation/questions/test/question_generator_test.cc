#include "simulation/questions/question_generator.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <map>

namespace mqa::questions {
namespace {

QuestionTemplates LoadDeployed() {
  const char* src = std::getenv("MQA_SOURCE_DIR");
  return QuestionTemplates::Load(std::string(src ? src : ".") + "/deploy/question_templates.yaml");
}

// A random scene: common categories appear often (a bias the balancer must undo).
sim::FrameTruth RandomScene(const std::vector<std::string>& cats, Rng& rng) {
  sim::FrameTruth t;
  const int n = static_cast<int>(rng.UniformInt(4, 10));
  for (int i = 0; i < n; ++i) {
    sim::ObjectTruth o;
    o.id = i + 1;
    // Skewed: low category indices are far more frequent.
    const double u = rng.Uniform();
    o.category = cats[static_cast<size_t>(u * u * static_cast<double>(cats.size()))];
    o.alone_pixels = 100;
    o.visible_fraction = rng.Uniform();
    t.objects.push_back(o);
  }
  for (int i = 1; i < n; ++i) {
    if (rng.Bernoulli(0.4)) {
      const int lower = static_cast<int>(rng.UniformInt(1, i));
      t.relations.push_back({i + 1, lower, sim::Relation::kAbove});
      t.relations.push_back({lower, i + 1, sim::Relation::kBelow});
    }
  }
  return t;
}

TEST(QuestionGeneratorTest, CandidatesIncludeAbsentCategories) {
  const QuestionTemplates templates = LoadDeployed();
  sim::FrameTruth t;
  t.objects.push_back({});
  t.objects[0].id = 1;
  t.objects[0].category = "pen";
  const auto c = CandidateQuestions(t, templates);
  int exist_no = 0;
  for (const auto& q : c) exist_no += q.program.type == QuestionType::kExist && q.answer == "no";
  EXPECT_EQ(exist_no, static_cast<int>(templates.Categories().size()) - 1);
}

TEST(QuestionGeneratorTest, BalancedAnswers) {
  const QuestionTemplates templates = LoadDeployed();
  const std::vector<std::string> cats = templates.Categories();
  Rng rng(7);
  BalanceState balance;
  std::map<std::string, std::map<std::string, int>> exist;  // category -> answer -> n
  std::map<std::string, int> counts, types;
  for (int scene = 0; scene < 400; ++scene) {
    Rng scene_rng = rng.Fork(static_cast<uint64_t>(scene));
    const sim::FrameTruth t = RandomScene(cats, scene_rng);
    const auto qs = GenerateQuestions(t, templates, balance, 4, scene_rng);
    ASSERT_EQ(qs.size(), 4u);
    for (const Question& q : qs) {
      EXPECT_EQ(q.answer, ComputeAnswer(q.program, t));
      EXPECT_EQ(templates.Parse(q.text).program, q.program);
      balance.Add(q);
      ++types[std::string(TypeName(q.program.type))];
      if (q.program.type == QuestionType::kExist) ++exist[q.program.a][q.answer];
      if (q.program.type == QuestionType::kCount) ++counts[q.answer];
    }
  }
  for (const auto& [type, n] : types)
    EXPECT_GT(n, 100) << type;  // of 1600; skewed scenes make EXIST rare
  for (const auto& [cat, answers] : exist) {
    const int yes = answers.count("yes") ? answers.at("yes") : 0;
    const int no = answers.count("no") ? answers.at("no") : 0;
    if (yes + no < 20) continue;
    EXPECT_NEAR(static_cast<double>(yes) / (yes + no), 0.5, 0.12) << cat;
  }
  int total = 0, top = 0;
  for (const auto& [a, n] : counts) total += n, top = std::max(top, n);
  EXPECT_LE(static_cast<double>(top) / total, 0.45);
  EXPECT_GE(counts.size(), 3u);
}

// Scenes where one category of several is hidden (the others show): EXIST "yes" about the
// hidden one (the question that needs a push) must be common, and yes/no stay balanced.
TEST(QuestionGeneratorTest, HiddenObjectsAreAskedAbout) {
  const QuestionTemplates templates = LoadDeployed();
  const std::vector<std::string> cats = templates.Categories();
  ASSERT_GE(cats.size(), 10u);
  Rng rng(11);
  BalanceState balance;
  int yes = 0, no = 0, hidden_yes = 0;
  for (int scene = 0; scene < 300; ++scene) {
    Rng scene_rng = rng.Fork(static_cast<uint64_t>(scene));
    sim::FrameTruth t;
    const size_t first = static_cast<size_t>(scene_rng.UniformInt(0, 3));
    for (int i = 0; i < 6; ++i) {
      sim::ObjectTruth o;
      o.id = i + 1;
      o.category = cats[first + static_cast<size_t>(i)];
      o.alone_pixels = 100;
      o.visible_fraction = i == 5 ? 0.1 : 0.9;
      t.objects.push_back(o);
    }
    const std::string hidden = t.objects.back().category;
    EXPECT_TRUE(AllInstancesHidden(t, hidden, 0.5));
    EXPECT_FALSE(AllInstancesHidden(t, t.objects.front().category, 0.5));
    for (const Question& q : GenerateQuestions(t, templates, balance, 4, scene_rng)) {
      balance.Add(q);
      if (q.program.type != QuestionType::kExist) continue;
      if (q.answer == "yes") {
        ++yes;
        hidden_yes += q.program.a == hidden;
      } else {
        ++no;
      }
    }
  }
  ASSERT_GT(yes + no, 100);
  EXPECT_NEAR(static_cast<double>(yes) / (yes + no), 0.5, 0.1);
  // By weight alone about 1 in 6; with the preference about 0.3 (the per-category yes cap
  // limits it: the hidden categories are present in most of these scenes).
  EXPECT_GE(static_cast<double>(hidden_yes) / yes, 0.25);
}

TEST(QuestionGeneratorTest, Deterministic) {
  const QuestionTemplates templates = LoadDeployed();
  Rng a(3), b(3);
  const sim::FrameTruth t = RandomScene(templates.Categories(), a);
  RandomScene(templates.Categories(), b);
  EXPECT_EQ(GenerateQuestions(t, templates, {}, 5, a), GenerateQuestions(t, templates, {}, 5, b));
}

}  // namespace
}  // namespace mqa::questions
