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
  // Of 1600; skewed scenes make EXIST rare.
  for (const auto& [type, n] : types) EXPECT_GT(n, 100) << type;
  for (const auto& [cat, answers] : exist) {
    const int yes = answers.count("yes") ? answers.at("yes") : 0;
    const int no = answers.count("no") ? answers.at("no") : 0;
    if (yes + no < 20) continue;
    EXPECT_NEAR(static_cast<double>(yes) / (yes + no), 0.5, 0.12) << cat;
  }
  // EXIST as a whole, not only per category (hard scenes hold most categories: yes dominated).
  int yes_all = 0, no_all = 0;
  for (const auto& [cat, answers] : exist) {
    yes_all += answers.count("yes") ? answers.at("yes") : 0;
    no_all += answers.count("no") ? answers.at("no") : 0;
  }
  EXPECT_NEAR(static_cast<double>(yes_all) / (yes_all + no_all), 0.5, 0.06);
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

TEST(QuestionGeneratorTest, NegativeKinds) {
  sim::FrameTruth t;
  for (const char* c : {"pen", "book", "key", "clock", "cup"}) {
    sim::ObjectTruth o;
    o.id = static_cast<int>(t.objects.size()) + 1;
    o.category = c;
    o.alone_pixels = 100;
    o.visible_fraction = 1.0;
    t.objects.push_back(o);
  }
  // book(2) on pen(1); key(3) under clock(4); cup(5) apart.
  t.relations = {{2, 1, sim::Relation::kAbove},
                 {1, 2, sim::Relation::kBelow},
                 {4, 3, sim::Relation::kAbove},
                 {3, 4, sim::Relation::kBelow}};
  auto kind = [&](const char* a, const char* b) {
    return SpatialNegativeKind({QuestionType::kSpatialYesNo, a, b}, t);
  };
  EXPECT_EQ(kind("pen", "book"), "");  // yes
  EXPECT_EQ(kind("book", "pen"), "on_top");
  EXPECT_EQ(kind("key", "pen"), "under_other");
  EXPECT_EQ(kind("cup", "pen"), "apart");
  EXPECT_EQ(kind("mouse", "pen"), "absent");
}

// Random scenes: most SPATIAL_YESNO negatives have A present, and neither spatial answer is
// predicted by whether the reference shows in frame 0.
TEST(QuestionGeneratorTest, HardNegativesAndVisibilityBalance) {
  const QuestionTemplates templates = LoadDeployed();
  const std::vector<std::string> cats = templates.Categories();
  Rng rng(5);
  BalanceState balance;
  int negatives = 0, hard = 0;
  std::map<std::string, std::map<std::string, int>> yesno, what;  // visibility -> answer -> n
  for (int scene = 0; scene < 500; ++scene) {
    Rng scene_rng = rng.Fork(static_cast<uint64_t>(scene));
    const sim::FrameTruth t = RandomScene(cats, scene_rng);
    for (const Question& q : GenerateQuestions(t, templates, balance, 4, scene_rng)) {
      balance.Add(q);
      if (q.program.type == QuestionType::kSpatialYesNo) {
        ASSERT_FALSE(q.reference_at_frame0.empty());
        ++yesno[q.reference_at_frame0][q.answer];
        if (q.answer == "no") {
          ++negatives;
          hard += SpatialNegativeKind(q.program, t) != "absent";
        }
      }
      if (q.program.type == QuestionType::kSpatialWhat) {
        ++what[q.reference_at_frame0][q.answer == "nothing" ? "nothing" : "something"];
      }
    }
  }
  ASSERT_GT(negatives, 50);
  // hard_negative_share 0.75 where the scene offers a hard negative; these scenes do not always.
  EXPECT_GE(static_cast<double>(hard) / negatives, 0.5);
  for (auto* groups : {&yesno, &what}) {
    for (const auto& [vis, answers] : *groups) {
      int n = 0, top = 0;
      for (const auto& [a, c] : answers) n += c, top = std::max(top, c);
      if (n < 30) continue;
      EXPECT_LE(static_cast<double>(top) / n, 0.7) << vis;  // weights only, no cap
    }
  }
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
