#include "components/common/log/log.h"

#include <gtest/gtest.h>

#include <regex>
#include <string>

namespace mqa {
namespace {

// One format: [time to the ms] [component] [level] message, on stderr only.
TEST(LogTest, OneLineWithTimeComponentAndLevelOnStderr) {
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  Log().info("before naming {}", 1);
  SetLogComponent("sim-node");
  Log().warn("push {} refused: {}", 42, "stale frame");
  Log().flush();
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(testing::internal::GetCapturedStdout(), "");
  const std::regex line(
      R"(\[\d{4}-\d\d-\d\d \d\d:\d\d:\d\d\.\d{3}\] \[mqa\] \[info\] before naming 1\n)"
      R"(\[\d{4}-\d\d-\d\d \d\d:\d\d:\d\d\.\d{3}\] \[sim-node\] \[warning\] push 42 refused: )"
      R"(stale frame\n)");
  EXPECT_TRUE(std::regex_match(err, line)) << err;
}

TEST(LogTest, DebugIsBelowTheDefaultLevel) {
  testing::internal::CaptureStderr();
  Log().debug("not shown");
  Log().flush();
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
}

}  // namespace
}  // namespace mqa
