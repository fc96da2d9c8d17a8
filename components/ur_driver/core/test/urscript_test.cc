#include "components/ur_driver/core/urscript.h"

#include <gtest/gtest.h>

#include <regex>

namespace mqa::ur_driver {
namespace {

int Count(const std::string& s, const std::string& word) {
  int n = 0;
  for (size_t at = s.find(word); at != std::string::npos; at = s.find(word, at + 1)) ++n;
  return n;
}

TEST(UrScriptTest, RendersAProgramWithMovejAndMovel) {
  const robot::PushPlanner planner = robot::MakeDefaultPushPlanner();
  const robot::PushPlan plan = planner.Plan({14, 14, 2, false}, sim::DepthImage(224, 224, 1.0f));
  ASSERT_TRUE(plan.accepted) << plan.reason;
  UrScriptMotion m;
  m.push_speed_m_s = 0.05;
  const std::string s = RenderUrScript(plan, m, "test");
  EXPECT_EQ(s.rfind("def mqa_push():\n", 0), 0u);
  EXPECT_EQ(s.substr(s.size() - 4), "end\n");
  EXPECT_EQ(Count(s, "movej("), 1);
  EXPECT_EQ(Count(s, "movel("), 5);
  EXPECT_NE(s.find("v=0.05"), std::string::npos);
  EXPECT_NE(s.find("set_tcp(p[0, 0, 0.15"), std::string::npos);
  // The push target's joints are the plan's.
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.6f",
                plan.joint_trajectory.points[plan.key_points[3]].positions[0]);
  EXPECT_NE(s.find(buf), std::string::npos);
}

TEST(UrScriptTest, RefusesRejectedPlans) {
  robot::PushPlan rejected;
  EXPECT_THROW(RenderUrScript(rejected, {}), std::invalid_argument);
}

}  // namespace
}  // namespace mqa::ur_driver
