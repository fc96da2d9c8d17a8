#include "components/cli/cli_args.h"

#include <gtest/gtest.h>

namespace mqa::cli {
namespace {

TEST(CliArgsTest, ParsesFlagsValuesAndPositionals) {
  const CliArgs a({"echo", "--count", "3", "--timeout=2.5", "--json", "rt/x"},
                  {"--count", "--timeout"}, {"--json"});
  EXPECT_EQ(a.GetInt("--count", 0, 0, 10), 3);
  EXPECT_DOUBLE_EQ(a.GetDouble("--timeout", 0, 0, 10), 2.5);
  EXPECT_TRUE(a.Has("--json"));
  EXPECT_EQ(a.positional(), (std::vector<std::string>{"echo", "rt/x"}));
}

TEST(CliArgsTest, ErrorsNameTheFlag) {
  EXPECT_THROW(CliArgs({"--bogus"}, {}, {}), std::invalid_argument);
  EXPECT_THROW(CliArgs({"--count"}, {"--count"}, {}), std::invalid_argument);
  const CliArgs a({"--count", "x"}, {"--count"}, {});
  try {
    a.GetInt("--count", 0, 0, 10);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--count"), std::string::npos);
  }
  const CliArgs b({"--timeout", "-1"}, {"--timeout"}, {});
  EXPECT_THROW(b.GetDouble("--timeout", 0, 0, 10), std::invalid_argument);
}

}  // namespace
}  // namespace mqa::cli
