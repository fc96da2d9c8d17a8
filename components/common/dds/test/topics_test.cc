#include "components/common/dds/topics.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace mqa::dds {
namespace {

TEST(TopicsTest, EveryTopicHasRosPrefixAndUniqueName) {
  std::set<std::string_view> names;
  for (const TopicInfo& t : kTopics) {
    EXPECT_TRUE(t.name.starts_with("rt/")) << t.name;
    EXPECT_TRUE(t.type_name.find("::msg::dds_::") != std::string_view::npos) << t.type_name;
    EXPECT_TRUE(names.insert(t.name).second) << "duplicate " << t.name;
  }
}

TEST(TopicsTest, FindAcceptsRosSpellings) {
  ASSERT_NE(FindTopic("rt/mqa/question"), nullptr);
  EXPECT_EQ(FindTopic("/mqa/question"), FindTopic("rt/mqa/question"));
  EXPECT_EQ(FindTopic("mqa/question"), FindTopic("rt/mqa/question"));
  EXPECT_EQ(FindTopic("/camera/color/image_raw")->qos, QosProfile::kSensorData);
  EXPECT_EQ(FindTopic("rt/mqa/scene_graph")->qos, QosProfile::kLatestState);
  EXPECT_EQ(FindTopic("rt/mqa/answer")->qos, QosProfile::kResult);
  EXPECT_EQ(FindTopic("rt/mqa/exploration/status")->qos, QosProfile::kResult);
  // Results are kept for callers that match late (issue 14).
  EXPECT_EQ(FindTopic("rt/mqa/action_result")->qos, QosProfile::kResult);
  EXPECT_EQ(FindTopic("/no/such/topic"), nullptr);
}

}  // namespace
}  // namespace mqa::dds
