#include "components/cli/wire_format.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace mqa::cli {
namespace {

mqa::msg::SceneGraph Graph() {
  mqa::msg::SceneGraph g;
  g.episode_id("ep");
  g.step(1);
  mqa::msg::SceneNode a, b;
  a.id(1);
  a.category("notebook");
  b.id(2);
  b.category("pen");
  g.nodes({a, b});
  mqa::msg::SceneEdge e;
  e.src(1);
  e.dst(2);
  e.relation(mqa::msg::RELATION_ABOVE);
  g.edges({e});
  return g;
}

TEST(WireFormatTest, SceneGraphJsonAndDot) {
  const auto j = nlohmann::json::parse(SceneGraphToJson(Graph()));
  EXPECT_EQ(j["nodes"].size(), 2u);
  EXPECT_EQ(j["nodes"][1]["category"], "pen");
  EXPECT_EQ(j["edges"][0]["relation"], "above");
  const std::string dot = SceneGraphToDot(Graph());
  EXPECT_NE(dot.find("n1 -> n2 [label=\"above\"]"), std::string::npos) << dot;
}

TEST(WireFormatTest, ImagesAreSummarised) {
  sensor_msgs::msg::Image image;
  image.width(224);
  image.height(224);
  image.encoding("rgb8");
  image.data().assign(224 * 224 * 3, 10);
  const std::string text = Format(image);
  EXPECT_NE(text.find("224x224 rgb8"), std::string::npos);
  EXPECT_LT(text.size(), 200u);  // never the pixels themselves
}

TEST(WireFormatTest, AnswerErrorAndOk) {
  mqa::msg::Answer a;
  a.question_id("q1");
  a.status(mqa::msg::ANSWER_STATUS_ERROR);
  a.error_message("cannot parse");
  EXPECT_NE(Format(a).find("ERROR: cannot parse"), std::string::npos);
  a.status(mqa::msg::ANSWER_STATUS_OK);
  a.answer_text("yes");
  EXPECT_NE(Format(a).find("answer=\"yes\""), std::string::npos);
}

}  // namespace
}  // namespace mqa::cli
