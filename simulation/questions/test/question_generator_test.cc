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
      // Seen references act through the weights only; hidden ones are capped like the types
      // (0.55 once the family holds min_family_count, plus the one that reaches the cap).
      EXPECT_LE(static_cast<double>(top) / n, vis == "hidden" ? 0.6 : 0.7) << vis;
    }
  }
}

// x lies over y (both relation directions, as the truth lists them).
void Stack(sim::FrameTruth* t, int x, int y) {
  t->relations.push_back({x, y, sim::Relation::kAbove});
  t->relations.push_back({y, x, sim::Relation::kBelow});
}

sim::ObjectTruth Object(int id, const std::string& category, double visible) {
  sim::ObjectTruth o;
  o.id = id;
  o.category = category;
  o.alone_pixels = 100;
  o.visible_pixels = static_cast<int>(100 * visible);
  o.visible_fraction = visible;
  return o;
}

// A tower: pen 1 under can 2 under book 3 under mouse 4 (and the mouse also partly over the can);
// pen 5 under the wallet 6; a clock 7 lying over the bottle 8 and the bottle partly over the
// clock (a cycle).
sim::FrameTruth Tower() {
  sim::FrameTruth t;
  t.objects = {Object(1, "pen", 0.0),   Object(2, "can", 0.2),   Object(3, "book", 0.3),
               Object(4, "mouse", 1.0), Object(5, "pen", 0.1),   Object(6, "wallet", 1.0),
               Object(7, "clock", 0.9), Object(8, "bottle", 0.6)};
  Stack(&t, 2, 1);
  Stack(&t, 3, 2);
  Stack(&t, 4, 3);
  Stack(&t, 4, 2);
  Stack(&t, 6, 5);
  Stack(&t, 7, 8);
  Stack(&t, 8, 7);
  return t;
}

TEST(QuestionGeneratorTest, LayersAboveIsTheLongestChainOver) {
  const sim::FrameTruth t = Tower();
  EXPECT_EQ(LayersAbove(t, 1), 3);  // can, book, mouse
  EXPECT_EQ(LayersAbove(t, 2), 2);  // book, mouse (the mouse's direct contact adds no layer)
  EXPECT_EQ(LayersAbove(t, 4), 0);
  EXPECT_EQ(LayersAbove(t, 5), 1);
  // The cycle is cut: finite, and each counts the other once.
  EXPECT_EQ(LayersAbove(t, 7), 1);
  EXPECT_EQ(LayersAbove(t, 8), 1);
  EXPECT_EQ(LayersAbove(t, 99), 0);  // not in the scene
}

TEST(QuestionGeneratorTest, EvidenceLayersAboveOverWhatIsStillMissing) {
  const sim::FrameTruth t = Tower();
  // One pen suffices for "yes": the shallower one (under the wallet alone).
  EXPECT_EQ(EvidenceLayersAbove({QuestionType::kExist, "pen", ""}, t, 0.5), 1);
  // A count needs both: the deeper one.
  EXPECT_EQ(EvidenceLayersAbove({QuestionType::kCount, "pen", ""}, t, 0.5), 3);
  // Answerable at frame 0: nothing is buried that the answer needs.
  EXPECT_EQ(EvidenceLayersAbove({QuestionType::kExist, "mouse", ""}, t, 0.5), 0);
  EXPECT_EQ(EvidenceLayersAbove({QuestionType::kExist, "key", ""}, t, 0.5), 0);
  EXPECT_EQ(EvidenceLayersAbove({QuestionType::kCount, "key", ""}, t, 0.5), 0);
  // What is under the wallet: the pen under it, one layer down.
  EXPECT_EQ(EvidenceLayersAbove({QuestionType::kSpatialWhat, "wallet", ""}, t, 0.5), 1);
}

TEST(QuestionGeneratorTest, AsksOnlyWithinReach) {
  const QuestionTemplates templates = LoadDeployed();
  const sim::FrameTruth t = Tower();
  // Every candidate carries its depth; the tower's pen count is 3 layers down.
  bool deep_count = false;
  for (const Question& q : CandidateQuestions(t, templates)) {
    EXPECT_EQ(q.evidence_layers_above, EvidenceLayersAbove(q.program, t, 0.5)) << q.text;
    deep_count |= q.program == Program{QuestionType::kCount, "pen", ""};
  }
  EXPECT_TRUE(deep_count);
  auto max_depth = [&](int bound) {
    GeneratorOptions o;
    o.max_layers_above = bound;
    int deepest = 0;
    for (uint64_t seed = 0; seed < 40; ++seed) {
      Rng rng(seed);
      for (const Question& q : GenerateQuestions(t, templates, {}, 30, rng, o)) {
        deepest = std::max(deepest, q.evidence_layers_above);
      }
    }
    return deepest;
  };
  EXPECT_EQ(max_depth(-1), 3);  // unbounded: the deep pen count is asked
  EXPECT_EQ(max_depth(1), 1);   // bounded: never beyond the bound, and the bound is reached
  EXPECT_EQ(max_depth(0), 0);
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
