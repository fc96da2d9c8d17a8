#include "components/cli/graph_command.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "components/graph_store/core/graph_db.h"

namespace mqa::cli {
namespace {

namespace fs = std::filesystem;

graph::SceneGraph MakeGraph(const std::string& episode, int step) {
  graph::SceneGraph g;
  g.episode_id = episode;
  g.step = step;
  graph::Node a;
  a.id = 1;
  a.category = "book";
  a.score = 0.875;
  a.bbox = {60.5, 80, 50, 40};
  a.mask_area_px = 1800;
  a.visible_fraction = 0.7;
  a.max_visible_fraction = 0.9;
  a.p_W = {0.0125, -0.03, 0.0175};
  a.first_step = 0;
  a.last_step = step;
  a.seen = true;
  a.visible_now = true;
  graph::Node b = a;
  b.id = 2;
  b.category = "pen";
  b.bbox = {75, 90, 30, 8};
  b.visible_now = false;
  g.nodes = {a, b};
  g.edges = {{2, 1, graph::Relation::kAbove, step, graph::EdgeSource::kObservedEarlier},
             {1, 2, graph::Relation::kBelow, step, graph::EdgeSource::kObservedEarlier},
             {1, 2, graph::Relation::kNearby, 0, graph::EdgeSource::kInferred}};
  return g;
}

std::string ReadAll(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

class GraphCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("mqa_graph_command_test_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    db_ = (dir_ / "graph.sqlite").string();
    graph_store::GraphDb db(db_);
    db.WriteStep(MakeGraph("ep-a", 0), 1);
    db.WriteStep(MakeGraph("ep-a", 1), 2);
    db.WriteStep(MakeGraph("ep-b", 0), 3);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
  std::string db_;
};

TEST_F(GraphCommandTest, JsonExportRoundTrips) {
  const fs::path out = dir_ / "g.json";
  ASSERT_EQ(
      RunGraphCommand({"--db", db_, "--episode", "ep-a", "--step", "1", "--out", out.string()}), 0);
  EXPECT_EQ(graph::SceneGraphFromJson(ReadAll(out)), MakeGraph("ep-a", 1));
  // No --step: the episode's highest step.
  ASSERT_EQ(RunGraphCommand({"--db", db_, "--episode", "ep-a", "--out", out.string()}), 0);
  EXPECT_EQ(graph::SceneGraphFromJson(ReadAll(out)).step, 1);
  // --db alone: the step written last, of any episode.
  ASSERT_EQ(RunGraphCommand({"--db", db_, "--out", out.string()}), 0);
  EXPECT_EQ(graph::SceneGraphFromJson(ReadAll(out)).episode_id, "ep-b");
}

TEST_F(GraphCommandTest, DotNamesTheNodes) {
  const fs::path out = dir_ / "g.dot";
  ASSERT_EQ(
      RunGraphCommand({"--db", db_, "--episode", "ep-a", "--format", "dot", "--out", out.string()}),
      0);
  const std::string dot = ReadAll(out);
  EXPECT_NE(dot.find("1: book"), std::string::npos);
  EXPECT_NE(dot.find("2: pen"), std::string::npos);
}

TEST_F(GraphCommandTest, PngOverABlankCanvasOrAFrame) {
  const fs::path out = dir_ / "g.png";
  ASSERT_EQ(RunGraphCommand({"--db", db_, "--episode", "ep-a", "--format", "png", "--scale", "2",
                             "--push", "10", "12", "3", "--out", out.string()}),
            0);
  cv::Mat img = cv::imread(out.string());
  EXPECT_EQ(img.cols, 448);
  EXPECT_EQ(img.rows, 448);
  const fs::path rgb = dir_ / "rgb.png";
  ASSERT_TRUE(cv::imwrite(rgb.string(), cv::Mat(224, 224, CV_8UC3, cv::Scalar(0, 80, 0))));
  ASSERT_EQ(RunGraphCommand({"--db", db_, "--episode", "ep-a", "--format", "png", "--rgb",
                             rgb.string(), "--scale", "1", "--out", out.string()}),
            0);
  img = cv::imread(out.string());
  EXPECT_EQ(img.cols, 224);
  EXPECT_EQ(img.at<cv::Vec3b>(60, 200), cv::Vec3b(0, 80, 0));  // the frame, away from boxes
}

TEST_F(GraphCommandTest, MissingGraphsAndBadUsage) {
  EXPECT_EQ(RunGraphCommand({"--db", db_, "--episode", "nope"}), 3);
  EXPECT_EQ(RunGraphCommand({"--db", db_, "--episode", "ep-a", "--step", "7"}), 3);
  EXPECT_EQ(RunGraphCommand({"--db", db_, "--step", "0"}), 2);  // --step needs --episode
  EXPECT_EQ(RunGraphCommand({"--db", (dir_ / "absent.sqlite").string(), "--episode", "x"}), 2);
  EXPECT_EQ(RunGraphCommand({"--db", db_, "--episode", "ep-a", "--format", "svg"}), 2);
  EXPECT_EQ(RunGraphCommand({"--colour"}), 2);
  EXPECT_EQ(RunGraphCommand({"episodes", "--db", db_, "--colour"}), 2);
  EXPECT_EQ(RunGraphCommand({"stray"}), 2);
  EXPECT_EQ(RunGraphCommand({"--db", db_, "--episode", "ep-a", "--push", "1", "2"}), 2);
  EXPECT_EQ(RunGraphCommand({"--db", db_, "--episode", "ep-a", "--format", "png", "--push", "1",
                             "2", "9", "--out", (dir_ / "x.png").string()}),
            2);  // direction outside 0..7
  EXPECT_FALSE(fs::exists(dir_ / "x.png"));
}

TEST_F(GraphCommandTest, EpisodesListsStepsAndNodeCounts) {
  testing::internal::CaptureStdout();
  ASSERT_EQ(RunGraphCommand({"episodes", "--db", db_}), 0);
  const std::string out = testing::internal::GetCapturedStdout();
  EXPECT_NE(out.find("ep-a"), std::string::npos);
  EXPECT_NE(out.find("ep-b"), std::string::npos);
  EXPECT_NE(out.find("2 episodes"), std::string::npos);
  // ep-a: 2 steps, 0..1, 2 nodes.
  std::istringstream lines(out);
  std::string line;
  bool found = false;
  while (std::getline(lines, line)) {
    std::istringstream f(line);
    std::string id, range;
    int steps = 0, nodes = 0;
    if (f >> id >> steps >> range >> nodes && id == "ep-a") {
      found = true;
      EXPECT_EQ(steps, 2);
      EXPECT_EQ(range, "0..1");
      EXPECT_EQ(nodes, 2);
    }
  }
  EXPECT_TRUE(found) << out;
}

TEST(DefaultGraphDbPath, IsTheGraphStoresDatabase) {
  EXPECT_EQ(DefaultGraphDbPath(), "/tmp/mqa/graph_store/graph.sqlite");
}

}  // namespace
}  // namespace mqa::cli
