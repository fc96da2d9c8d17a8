// `mqa train relations` on a tiny generated split: pairs come out labelled by the truth, the
// forest beats chance on them, the same seed writes the same model, and bad options are named.

#include "components/eval/relation_training.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "components/eval/graph_eval.h"
#include "simulation/dataset/test/write_split.h"

namespace mqa::eval {
namespace {

namespace fs = std::filesystem;

class RelationTraining : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(
        (fs::temp_directory_path() / ("relation_training_" + std::to_string(::getpid()))).string());
    fs::remove_all(*dir_);
    dataset::testing::WriteSplit(*dir_ + "/train", dataset::Split::kTrain,
                                 dataset::Difficulty::kHard, 6, 1, 3);
    dataset::testing::WriteSplit(*dir_ + "/val", dataset::Split::kVal, dataset::Difficulty::kHard,
                                 3, 1, 4);
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
  }
  static RelationTrainOptions Options(const std::string& out) {
    RelationTrainOptions o;
    o.data = {*dir_ + "/train"};
    o.val = {*dir_ + "/val"};
    o.categories = {"book", "pen", "key", "notebook", "clock", "scissors"};
    o.forest.trees = 10;
    o.forest.min_samples_per_leaf = 3;
    o.out = *dir_ + "/" + out;
    o.curve_path = *dir_ + "/" + out + ".png";
    return o;
  }
  static std::string Bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
  }
  static std::string* dir_;
};
std::string* RelationTraining::dir_ = nullptr;

TEST_F(RelationTraining, TrainsAForestThatBeatsChanceOnItsPairs) {
  const RelationTrainOptions o = Options("a.forest");
  const RelationTrainReport r = TrainRelations(o);
  ASSERT_GT(r.train_rows, 20u);
  EXPECT_GT(r.train_positive, 0u);
  EXPECT_LT(r.train_positive, r.train_rows);
  EXPECT_EQ(r.train_rows % 2, 0u);  // both orders of each pair
  EXPECT_GT(r.val_rows, 0u);
  EXPECT_EQ(r.curve.size(), 31u);
  EXPECT_TRUE(fs::exists(o.curve_path));
  const graph::RelationForest f = graph::RelationForest::Load(o.out);
  EXPECT_DOUBLE_EQ(f.threshold(), r.threshold);
  EXPECT_EQ(f.categories(), o.categories);
  // On its own training pairs: better than calling every pair stacked (precision = the
  // share of pairs that are stacked, about half of the unordered candidates or fewer).
  GraphEvalOptions g;
  g.collect_relation_samples = true;
  g.relation_categories = o.categories;
  const GraphEvalReport train = RunGraphEval(o.data[0], g);
  const ThresholdPoint p =
      ScorePairs(train.relation_samples, f, f.threshold(), train.relation_truth_outside);
  const double share_stacked = 2.0 * r.train_positive / r.train_rows;
  EXPECT_GT(p.precision, share_stacked + 0.1) << "share " << share_stacked;
  EXPECT_GT(p.recall, 0.5);
}

TEST_F(RelationTraining, TheSameSeedWritesTheSameModel) {
  TrainRelations(Options("s1.forest"));
  TrainRelations(Options("s2.forest"));
  EXPECT_EQ(Bytes(*dir_ + "/s1.forest"), Bytes(*dir_ + "/s2.forest"));
}

TEST_F(RelationTraining, BadOptionsAreNamed) {
  RelationTrainOptions o = Options("bad.forest");
  o.data.clear();
  EXPECT_THROW(
      {
        try {
          TrainRelations(o);
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("--data"), std::string::npos);
          throw;
        }
      },
      std::invalid_argument);
  o = Options("bad.forest");
  o.out.clear();
  EXPECT_THROW(TrainRelations(o), std::invalid_argument);
  o = Options("bad.forest");
  o.data = {*dir_ + "/nonexistent"};
  EXPECT_ANY_THROW(TrainRelations(o));
}

}  // namespace
}  // namespace mqa::eval
