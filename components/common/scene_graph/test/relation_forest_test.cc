// The forest of relation mode `learned`: it learns a rule from pairs, the same seed gives the
// same forest, a file round-trips, and bad samples or files give errors naming what is wrong.

#include "components/common/scene_graph/relation_forest.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <unistd.h>

#include "components/common/catalogue/catalogue.h"
#include "components/common/config/deploy_path.h"
#include "components/common/random/random.h"

namespace mqa::graph {
namespace {

// Random rows over two categories; stacked exactly when the median depth step (column 6)
// exceeds 4 mm and the first one's category is the second of the list.
RelationSamples Rule(int rows, uint64_t seed) {
  RelationSamples s;
  s.categories = {"book", "pen"};
  Rng rng(seed);
  const int cols = s.columns();
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < kPairGeometricFeatures; ++c) {
      s.features.push_back(static_cast<float>(rng.Uniform(-0.01, 0.01)));
    }
    const int cat = static_cast<int>(rng.UniformInt(0, 1));
    for (int c = 0; c < 4; ++c) s.features.push_back(c == cat ? 1.0f : 0.0f);
    const float* row = &s.features[static_cast<size_t>(r) * cols];
    s.labels.push_back(row[6] > 0.004f && cat == 1 ? 1.0f : 0.0f);
  }
  return s;
}

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("relation_forest_test_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

TEST(RelationForest, LearnsARuleItWasNotTold) {
  const RelationSamples train = Rule(3000, 1), test = Rule(1000, 2);
  RelationForestOptions o;
  o.trees = 20;
  o.min_samples_per_leaf = 5;
  const RelationForest f = RelationForest::Train(train, o);
  int right = 0, positives = 0;
  for (size_t r = 0; r < test.rows(); ++r) {
    const double s = f.Score(&test.features[r * test.columns()]);
    ASSERT_GE(s, 0.0);
    ASSERT_LE(s, 1.0);
    right += (s >= 0.5) == (test.labels[r] > 0);
    positives += test.labels[r] > 0;
  }
  // About a fifth are stacked: always "no" scores ~0.8; the forest must do far better.
  EXPECT_GT(positives, 100);
  EXPECT_GT(right, 970);
  EXPECT_EQ(f.trees(), 20);
  EXPECT_GT(f.nodes(), 20u);
}

TEST(RelationForest, TheSameSeedGivesTheSameForest) {
  const RelationSamples train = Rule(800, 3), test = Rule(200, 4);
  RelationForestOptions o;
  o.trees = 8;
  const RelationForest a = RelationForest::Train(train, o), b = RelationForest::Train(train, o);
  o.seed = 2;
  const RelationForest c = RelationForest::Train(train, o);
  bool differs = false;
  for (size_t r = 0; r < test.rows(); ++r) {
    const float* row = &test.features[r * test.columns()];
    EXPECT_EQ(a.Score(row), b.Score(row));
    differs |= a.Score(row) != c.Score(row);
  }
  EXPECT_TRUE(differs) << "another seed should draw other bootstraps";
}

TEST(RelationForest, AFileRoundTrips) {
  const RelationSamples train = Rule(500, 5);
  RelationForestOptions o;
  o.trees = 5;
  o.threshold = 0.35;
  const RelationForest f = RelationForest::Train(train, o, R"({"seed":1})");
  const std::string path = TempPath("round_trip.forest");
  f.Save(path);
  const RelationForest g = RelationForest::Load(path);
  EXPECT_EQ(g.categories(), f.categories());
  EXPECT_DOUBLE_EQ(g.threshold(), 0.35);
  EXPECT_EQ(g.training_json(), R"({"seed":1})");
  EXPECT_EQ(g.nodes(), f.nodes());
  for (size_t r = 0; r < train.rows(); ++r) {
    const float* row = &train.features[r * train.columns()];
    ASSERT_EQ(g.Score(row), f.Score(row));
  }
  std::filesystem::remove(path);
}

// The message of what `f` throws as E (empty when it does not throw E).
template <typename E, typename F>
std::string ErrorOf(F f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  return "";
}

TEST(RelationForest, BadSamplesNameTheField) {
  RelationForestOptions o;
  o.trees = 2;
  RelationSamples s = Rule(50, 6);
  EXPECT_NE(ErrorOf<std::invalid_argument>([&] {
              RelationForest::Train({}, o);
            }).find("no training pairs"),
            std::string::npos);
  RelationSamples bad = s;
  bad.labels[3] = 2;
  EXPECT_NE(ErrorOf<std::invalid_argument>([&] {
              RelationForest::Train(bad, o);
            }).find("samples.labels[3]"),
            std::string::npos);
  bad = s;
  bad.features[5 * s.columns() + 7] = std::nanf("");
  EXPECT_NE(
      ErrorOf<std::invalid_argument>([&] { RelationForest::Train(bad, o); }).find("row 5 column 7"),
      std::string::npos);
  bad = s;
  bad.features.pop_back();
  EXPECT_NE(ErrorOf<std::invalid_argument>([&] {
              RelationForest::Train(bad, o);
            }).find("samples.features"),
            std::string::npos);
  RelationForestOptions zero = o;
  zero.trees = 0;
  EXPECT_NE(ErrorOf<std::invalid_argument>([&] { RelationForest::Train(s, zero); }).find("trees"),
            std::string::npos);
  RelationForestOptions t = o;
  t.threshold = 1.5;
  EXPECT_NE(ErrorOf<std::invalid_argument>([&] { RelationForest::Train(s, t); }).find("threshold"),
            std::string::npos);
}

TEST(RelationForest, MissingCorruptAndTruncatedFilesNameThePath) {
  const std::string missing = TempPath("missing.forest");
  EXPECT_NE(ErrorOf<std::runtime_error>([&] { RelationForest::Load(missing); }).find(missing),
            std::string::npos);
  const std::string garbage = TempPath("garbage.forest");
  std::ofstream(garbage) << "this is not a forest";
  const std::string g = ErrorOf<std::runtime_error>([&] { RelationForest::Load(garbage); });
  EXPECT_NE(g.find(garbage), std::string::npos) << g;
  // A real model cut in half.
  RelationForestOptions o;
  o.trees = 3;
  const std::string whole = TempPath("whole.forest"), half = TempPath("half.forest");
  RelationForest::Train(Rule(300, 7), o).Save(whole);
  const auto size = std::filesystem::file_size(whole);
  std::filesystem::copy_file(whole, half, std::filesystem::copy_options::overwrite_existing);
  std::filesystem::resize_file(half, size / 2);
  const std::string h = ErrorOf<std::runtime_error>([&] { RelationForest::Load(half); });
  EXPECT_NE(h.find("corrupt"), std::string::npos) << h;
  for (const auto& p : {garbage, whole, half}) std::filesystem::remove(p);
}

// The shipped forest (deploy/models/relations.forest) loads with this build's features, over
// the catalogue's categories, and scores a row.
TEST(RelationForest, TheShippedForestLoads) {
  const RelationForest f = RelationForest::Load(DeployPath("models/relations.forest"));
  std::vector<std::string> catalogue;
  const sim::Catalogue cat = sim::Catalogue::LoadFile(sim::DefaultCataloguePath());
  for (const auto& c : cat.categories()) {
    catalogue.push_back(c.name);
  }
  EXPECT_EQ(f.categories(), catalogue);
  EXPECT_GT(f.threshold(), 0.0);
  EXPECT_LT(f.threshold(), 1.0);
  std::vector<float> row(static_cast<size_t>(PairFeatureCount(catalogue.size())), 0.0f);
  const double s = f.Score(row.data());
  EXPECT_GE(s, 0.0);
  EXPECT_LE(s, 1.0);
}

TEST(UseRelationMode, LoadsTheForestOnlyForLearned) {
  RelationOptions o;
  UseRelationMode("mask", "/nonexistent.forest", &o);
  EXPECT_EQ(o.mode, RelationMode::kMask);
  EXPECT_EQ(o.scorer, nullptr);
  EXPECT_THROW(UseRelationMode("learned", "/nonexistent.forest", &o), std::runtime_error);
  EXPECT_THROW(UseRelationMode("boxes", "", &o), std::invalid_argument);
}

}  // namespace
}  // namespace mqa::graph
