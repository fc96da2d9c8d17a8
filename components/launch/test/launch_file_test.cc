#include "components/launch/launch_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>

namespace mqa::launch {
namespace {

using ::testing::HasSubstr;

// The message of the std::invalid_argument that parsing `text` throws ("" if none).
std::string ErrorOf(const std::string& text) {
  try {
    ParseLaunchText(text, "test.yaml");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(LaunchFileTest, ParsesEveryField) {
  const LaunchFile file = ParseLaunchText(R"(# demo
domain_id: 42
shutdown_grace_s: 2.5
restart_backoff_s: 0.25
components:
  - name: sim
    executable: mqa-sim-node
    args: ["--config", "deploy/sim.yaml"]
    env: {KEY: value, OTHER_1: "two words"}
    restart: on-failure
    max_restarts: 5
    required: true
    start_delay_s: 0.5
  - name: ur_driver
    executable: /usr/bin/env
    restart: always
    required: false
  - name: planner.v2
    executable: ./planner
)",
                                          "demo.yaml");
  EXPECT_EQ(file.source, "demo.yaml");
  EXPECT_EQ(file.domain_id, 42);
  EXPECT_DOUBLE_EQ(file.shutdown_grace_s, 2.5);
  EXPECT_DOUBLE_EQ(file.restart_backoff_s, 0.25);
  ASSERT_EQ(file.components.size(), 3u);

  const ComponentSpec& sim = file.components[0];
  EXPECT_EQ(sim.name, "sim");
  EXPECT_EQ(sim.executable, "mqa-sim-node");
  EXPECT_THAT(sim.args, ::testing::ElementsAre("--config", "deploy/sim.yaml"));
  ASSERT_EQ(sim.env.size(), 2u);
  EXPECT_EQ(sim.env[0], (std::pair<std::string, std::string>("KEY", "value")));
  EXPECT_EQ(sim.env[1], (std::pair<std::string, std::string>("OTHER_1", "two words")));
  EXPECT_EQ(sim.restart, RestartPolicy::kOnFailure);
  EXPECT_EQ(sim.max_restarts, 5);
  EXPECT_TRUE(sim.required);
  EXPECT_DOUBLE_EQ(sim.start_delay_s, 0.5);
  EXPECT_EQ(sim.line, 6);

  const ComponentSpec& ur = file.components[1];
  EXPECT_EQ(ur.restart, RestartPolicy::kAlways);
  EXPECT_FALSE(ur.required);
  EXPECT_EQ(ur.line, 14);

  // Defaults.
  const ComponentSpec& planner = file.components[2];
  EXPECT_EQ(planner.name, "planner.v2");
  EXPECT_TRUE(planner.args.empty());
  EXPECT_TRUE(planner.env.empty());
  EXPECT_EQ(planner.restart, RestartPolicy::kNever);
  EXPECT_EQ(planner.max_restarts, 3);
  EXPECT_TRUE(planner.required);
  EXPECT_DOUBLE_EQ(planner.start_delay_s, 0.0);
}

TEST(LaunchFileTest, TopLevelDefaults) {
  const LaunchFile file = ParseLaunchText("components:\n  - {name: a, executable: sh}\n", "x");
  EXPECT_EQ(file.domain_id, 0);
  EXPECT_DOUBLE_EQ(file.shutdown_grace_s, 5.0);
  EXPECT_DOUBLE_EQ(file.restart_backoff_s, 0.5);
}

TEST(LaunchFileTest, RestartPolicyNames) {
  EXPECT_STREQ(RestartPolicyName(RestartPolicy::kNever), "never");
  EXPECT_STREQ(RestartPolicyName(RestartPolicy::kOnFailure), "on-failure");
  EXPECT_STREQ(RestartPolicyName(RestartPolicy::kAlways), "always");
}

TEST(LaunchFileTest, BadRestartNamesKeyLineAndValue) {
  EXPECT_EQ(ErrorOf("domain_id: 1\n"
                    "components:\n"
                    "  - name: a\n"
                    "    executable: sh\n"
                    "  - name: b\n"
                    "    executable: sh\n"
                    "    restart: sometimes\n"),
            "test.yaml:7: key 'components[1].restart': expected never|on-failure|always, got "
            "'sometimes'");
}

TEST(LaunchFileTest, UnknownKeys) {
  EXPECT_THAT(ErrorOf("domain_id: 1\nfoo: 2\ncomponents:\n  - {name: a, executable: sh}\n"),
              HasSubstr("test.yaml:2: key 'foo': unknown key"));
  EXPECT_THAT(ErrorOf("components:\n  - name: a\n    executable: sh\n    restarts: always\n"),
              HasSubstr("test.yaml:4: key 'components[0].restarts': unknown key"));
}

TEST(LaunchFileTest, WrongTypes) {
  EXPECT_THAT(ErrorOf("domain_id: forty\ncomponents:\n  - {name: a, executable: sh}\n"),
              HasSubstr("test.yaml:1: key 'domain_id': expected an integer, got 'forty'"));
  EXPECT_THAT(ErrorOf("components:\n  - name: a\n    executable: sh\n    args: --verbose\n"),
              HasSubstr("test.yaml:4: key 'components[0].args': expected a list of strings"));
  EXPECT_THAT(ErrorOf("components:\n  - name: a\n    executable: sh\n    args: [x, [y]]\n"),
              HasSubstr("test.yaml:4: key 'components[0].args[1]': expected a string, got a list"));
  EXPECT_THAT(ErrorOf("components:\n  - name: a\n    executable: sh\n    env: [A, B]\n"),
              HasSubstr("test.yaml:4: key 'components[0].env': expected a map"));
  EXPECT_THAT(ErrorOf("components:\n  - name: a\n    executable: sh\n    env: {A: {b: 1}}\n"),
              HasSubstr("key 'components[0].env.A': expected a string, got a map"));
  EXPECT_THAT(ErrorOf("components:\n  - name: a\n    executable: sh\n    required: maybe\n"),
              HasSubstr("test.yaml:4: key 'components[0].required': expected true or false"));
  EXPECT_THAT(ErrorOf("components:\n  - name: a\n    executable: sh\n    max_restarts: 1.5\n"),
              HasSubstr("test.yaml:4: key 'components[0].max_restarts': expected an integer"));
  EXPECT_THAT(ErrorOf("components:\n  - name: a\n    executable: sh\n    start_delay_s: soon\n"),
              HasSubstr("test.yaml:4: key 'components[0].start_delay_s': expected a number"));
  EXPECT_THAT(ErrorOf("components:\n  - name: [a]\n    executable: sh\n"),
              HasSubstr("test.yaml:2: key 'components[0].name': expected a string, got a list"));
  EXPECT_THAT(ErrorOf("components: {a: 1}\n"),
              HasSubstr("test.yaml:1: key 'components': expected a non-empty list, got a map"));
  EXPECT_THAT(ErrorOf("components: []\n"), HasSubstr("key 'components': expected a non-empty"));
  EXPECT_THAT(ErrorOf("components:\n  - just-a-string\n"),
              HasSubstr("test.yaml:2: key 'components[0]': expected a map"));
}

TEST(LaunchFileTest, MissingNameOrExecutable) {
  EXPECT_THAT(ErrorOf("domain_id: 1\ncomponents:\n  - executable: sh\n"),
              HasSubstr("test.yaml:3: key 'components[0].name': missing"));
  EXPECT_THAT(ErrorOf("components:\n  - name: a\n    executable: sh\n  - name: b\n"),
              HasSubstr("test.yaml:4: key 'components[1].executable': missing"));
  EXPECT_THAT(ErrorOf("domain_id: 1\n"), HasSubstr("test.yaml:1: key 'components': missing"));
  EXPECT_THAT(ErrorOf("components:\n  - name: a\n    executable: ''\n"),
              HasSubstr("test.yaml:3: key 'components[0].executable': must not be empty"));
  EXPECT_THAT(ErrorOf("components:\n  - name: a\n    executable:\n"),
              HasSubstr("key 'components[0].executable': expected a string, got null"));
}

TEST(LaunchFileTest, DuplicateNamesAndKeys) {
  EXPECT_EQ(ErrorOf("components:\n"
                    "  - name: sim\n"
                    "    executable: sh\n"
                    "  - name: sim\n"
                    "    executable: sh\n"),
            "test.yaml:4: key 'components[1].name': duplicate name 'sim' (first at line 2)");
  EXPECT_THAT(ErrorOf("domain_id: 1\ndomain_id: 2\ncomponents:\n  - {name: a, executable: sh}\n"),
              HasSubstr("test.yaml:2: key 'domain_id': duplicate key"));
}

TEST(LaunchFileTest, BadValues) {
  EXPECT_THAT(ErrorOf("components:\n  - name: a\n    executable: sh\n    max_restarts: -1\n"),
              HasSubstr("test.yaml:4: key 'components[0].max_restarts': must be >= 0, got -1"));
  EXPECT_THAT(ErrorOf("components:\n  - name: a\n    executable: sh\n    start_delay_s: -0.5\n"),
              HasSubstr("test.yaml:4: key 'components[0].start_delay_s': must be >= 0"));
  EXPECT_THAT(ErrorOf("shutdown_grace_s: -1\ncomponents:\n  - {name: a, executable: sh}\n"),
              HasSubstr("test.yaml:1: key 'shutdown_grace_s': must be >= 0"));
  EXPECT_THAT(ErrorOf("domain_id: -3\ncomponents:\n  - {name: a, executable: sh}\n"),
              HasSubstr("test.yaml:1: key 'domain_id': expected 0..232, got -3"));
  EXPECT_THAT(ErrorOf("domain_id: 233\ncomponents:\n  - {name: a, executable: sh}\n"),
              HasSubstr("key 'domain_id': expected 0..232, got 233"));
  EXPECT_THAT(ErrorOf("components:\n  - name: a b\n    executable: sh\n"),
              HasSubstr("test.yaml:2: key 'components[0].name': expected letters"));
  EXPECT_THAT(ErrorOf("components:\n  - name: a\n    executable: sh\n    env: {1X: y}\n"),
              HasSubstr("key 'components[0].env.1X': not a valid environment variable name"));
  EXPECT_THAT(
      ErrorOf("components:\n  - name: a\n    executable: sh\n    env: {MQA_DOMAIN_ID: 3}\n"),
      HasSubstr("key 'components[0].env.MQA_DOMAIN_ID': set by the launcher"));
  EXPECT_THAT(ErrorOf("components:\n  - name: a\n    executable: sh\n    start_delay_s: .inf\n"),
              HasSubstr("key 'components[0].start_delay_s': expected a number"));
}

TEST(LaunchFileTest, MalformedYamlNamesLine) {
  EXPECT_THAT(ErrorOf("domain_id: 1\ncomponents:\n  - name: a\n   executable: sh\n"),
              HasSubstr("test.yaml:4: malformed YAML"));
  EXPECT_THAT(ErrorOf("domain_id: 1\ncomponents: [ {name: a\n"),
              ::testing::MatchesRegex("test.yaml:[23]: malformed YAML: .+"));
  EXPECT_THAT(ErrorOf(""), HasSubstr("test.yaml:1: expected a map with keys domain_id and "
                                     "components, got null"));
  EXPECT_THAT(ErrorOf("- a\n- b\n"), HasSubstr("test.yaml:1: expected a map"));
}

TEST(LaunchFileTest, UnreadableFile) {
  try {
    ParseLaunchFile("/nonexistent/launch.yaml");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/launch.yaml: cannot read launch file"));
  }
}

TEST(LaunchFileTest, FormatNamesEveryComponent) {
  const LaunchFile file = ParseLaunchText(
      "domain_id: 9\ncomponents:\n  - {name: a, executable: sh, args: [-c, 'echo hi'], "
      "restart: on-failure, env: {K: v}}\n  - {name: b, executable: env, required: false}\n",
      "plan.yaml");
  const std::string plan = FormatLaunchFile(file);
  EXPECT_THAT(plan, HasSubstr("domain_id: 9"));
  EXPECT_THAT(plan, HasSubstr("  - a: sh '-c' 'echo hi'"));
  EXPECT_THAT(plan, HasSubstr("restart: on-failure (max 3), required: yes"));
  EXPECT_THAT(plan, HasSubstr("env K=v"));
  EXPECT_THAT(plan, HasSubstr("  - b: env"));
  EXPECT_THAT(plan, HasSubstr("restart: never, required: no"));
}

// The example launch files in deploy/launch/ stay valid.
TEST(LaunchFileTest, DeployExamplesParse) {
  const char* source_dir = std::getenv("MQA_SOURCE_DIR");
  ASSERT_NE(source_dir, nullptr) << "MQA_SOURCE_DIR is set by mqa_cc_test";
  const LaunchFile demo = ParseLaunchFile(std::string(source_dir) + "/deploy/launch/demo.yaml");
  std::vector<std::string> executables;
  for (const ComponentSpec& c : demo.components) executables.push_back(c.executable);
  EXPECT_THAT(executables, ::testing::IsSupersetOf({"mqa-sim-node", "mqa-ur-driver-node"}));
  // The whole system on one host, and the answering half of a two-machine setup.
  const LaunchFile local = ParseLaunchFile(std::string(source_dir) + "/deploy/launch/local.yaml");
  executables.clear();
  for (const ComponentSpec& c : local.components) executables.push_back(c.executable);
  EXPECT_THAT(executables, ::testing::UnorderedElementsAre(
                               "mqa-sim-node", "mqa-ur-driver-node", "mqa-perception-node",
                               "mqa-graph-store-node", "mqa-planner-node", "mqa-qa-node"));
  const LaunchFile answering =
      ParseLaunchFile(std::string(source_dir) + "/deploy/launch/answering.yaml");
  executables.clear();
  for (const ComponentSpec& c : answering.components) executables.push_back(c.executable);
  EXPECT_THAT(executables,
              ::testing::UnorderedElementsAre("mqa-perception-node", "mqa-graph-store-node",
                                              "mqa-planner-node", "mqa-qa-node"));
}

}  // namespace
}  // namespace mqa::launch
