// `mqa launch` end to end: RunLaunchCommand in process for usage and dry runs, `mqa launch`
// binary as a subprocess (from MQA_BIN_DIR) for signals and exit codes.
#include "components/cli/launch_command.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

extern char** environ;

namespace mqa::cli {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

// Generous guard against a hung launcher; never a pass/fail criterion.
constexpr auto kHangGuard = std::chrono::seconds(60);

class TempDir {
 public:
  TempDir() {
    char name[] = "/tmp/mqa_launch_command_test_XXXXXX";
    path_ = mkdtemp(name);
  }
  ~TempDir() { std::system(("rm -rf '" + path_ + "'").c_str()); }
  std::string Write(const std::string& file, const std::string& text) const {
    const std::string path = path_ + "/" + file;
    std::ofstream(path) << text;
    return path;
  }

 private:
  std::string path_;
};

std::string BinDir() {
  const char* dir = std::getenv("MQA_BIN_DIR");
  return dir ? dir : "";
}

// `mqa launch ARGS` as a child with stdout and stderr on one pipe.
class LaunchProcess {
 public:
  explicit LaunchProcess(const std::vector<std::string>& args) {
    std::vector<std::string> words = {BinDir() + "/mqa", "launch"};
    words.insert(words.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& w : words) argv.push_back(w.data());
    argv.push_back(nullptr);
    int fds[2];
    EXPECT_EQ(pipe2(fds, O_CLOEXEC), 0);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, fds[1], 1);
    posix_spawn_file_actions_adddup2(&actions, fds[1], 2);
    const int rc = posix_spawn(&pid_, argv[0], &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    close(fds[1]);
    EXPECT_EQ(rc, 0) << "cannot run " << argv[0] << " (MQA_BIN_DIR=" << BinDir() << ")";
    fd_ = fds[0];
    deadline_ = std::chrono::steady_clock::now() + kHangGuard;
  }
  ~LaunchProcess() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    if (fd_ >= 0) close(fd_);
  }

  // Reads until `text` has appeared `count` times or the output ends; returns whether it did.
  bool WaitFor(const std::string& text, int count = 1) {
    while (Occurrences(text) < count) {
      if (!ReadSome()) return false;
    }
    return true;
  }

  void Signal(int signal_number) { kill(pid_, signal_number); }

  // Reads to the end of the output and returns the exit code (-1 on hang or signal).
  int Wait() {
    while (ReadSome()) {
    }
    int status = 0;
    if (std::chrono::steady_clock::now() >= deadline_) kill(pid_, SIGKILL);
    waitpid(pid_, &status, 0);
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  const std::string& output() const { return output_; }

 private:
  int Occurrences(const std::string& text) const {
    int n = 0;
    for (std::size_t at = output_.find(text); at != std::string::npos;
         at = output_.find(text, at + text.size())) {
      ++n;
    }
    return n;
  }

  bool ReadSome() {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline_ - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      ADD_FAILURE() << "mqa launch hung; output so far:\n" << output_;
      return false;
    }
    pollfd p{fd_, POLLIN, 0};
    if (poll(&p, 1, static_cast<int>(left.count())) <= 0) return ReadSome();
    char buffer[4096];
    const ssize_t n = read(fd_, buffer, sizeof(buffer));
    if (n <= 0) return false;
    output_.append(buffer, static_cast<std::size_t>(n));
    return true;
  }

  pid_t pid_ = -1;
  int fd_ = -1;
  std::string output_;
  std::chrono::steady_clock::time_point deadline_;
};

constexpr const char* kTwoServices = R"(domain_id: 17
components:
  - name: alpha
    executable: /bin/sh
    args: ["-c", "trap 'echo got-term; exit 0' TERM; echo ready $MQA_DOMAIN_ID; while :; do sleep 0.05; done"]
  - name: beta
    executable: sh
    args: ["-c", "trap 'echo got-term; exit 0' TERM; echo ready $MQA_DOMAIN_ID; while :; do sleep 0.05; done"]
    restart: always
)";

class SignalTest : public ::testing::TestWithParam<int> {};

TEST_P(SignalTest, ForwardsToChildrenAndExitsZero) {
  TempDir dir;
  LaunchProcess launch({dir.Write("services.yaml", kTwoServices)});
  ASSERT_TRUE(launch.WaitFor("ready 17\n", 2)) << launch.output();
  launch.Signal(GetParam());
  EXPECT_EQ(launch.Wait(), 0) << launch.output();
  const std::string& out = launch.output();
  EXPECT_THAT(out, HasSubstr("[alpha] ready 17\n"));
  EXPECT_THAT(out, HasSubstr("[beta] ready 17\n"));
  EXPECT_THAT(out, HasSubstr("[alpha] got-term\n"));
  EXPECT_THAT(out, HasSubstr("[beta] got-term\n"));
  EXPECT_THAT(out, HasSubstr("[launch] received " +
                             std::string(GetParam() == SIGINT ? "SIGINT" : "SIGTERM") +
                             ": stopping 2 component(s)"));
  EXPECT_THAT(out, Not(HasSubstr("restarting")));  // a stopped `always` is not restarted
}

INSTANTIATE_TEST_SUITE_P(SigintAndSigterm, SignalTest, ::testing::Values(SIGTERM, SIGINT));

TEST(LaunchCommandTest, SecondSignalKillsAtOnce) {
  TempDir dir;
  LaunchProcess launch({dir.Write("stubborn.yaml", R"(shutdown_grace_s: 600
components:
  - name: stubborn
    executable: /bin/sh
    args: ["-c", "trap '' TERM; echo ready; while :; do sleep 0.05; done"]
)")});
  ASSERT_TRUE(launch.WaitFor("ready\n")) << launch.output();
  launch.Signal(SIGTERM);
  ASSERT_TRUE(launch.WaitFor("stopping 1 component(s)")) << launch.output();
  launch.Signal(SIGTERM);
  EXPECT_EQ(launch.Wait(), 0) << launch.output();
  EXPECT_THAT(launch.output(), HasSubstr("stubborn (received SIGTERM again), sending SIGKILL"));
  EXPECT_THAT(launch.output(), HasSubstr("stubborn was killed by signal 9 (SIGKILL)"));
}

TEST(LaunchCommandTest, RequiredComponentFailingForGoodExitsNonZero) {
  TempDir dir;
  LaunchProcess launch({dir.Write("flaky.yaml", R"(restart_backoff_s: 0.01
components:
  - name: flaky
    executable: sh
    args: ["-c", "echo run; exit 1"]
    restart: on-failure
    max_restarts: 2
    required: true
)")});
  EXPECT_EQ(launch.Wait(), 1) << launch.output();
  EXPECT_THAT(launch.output(), HasSubstr("[launch] flaky exited with code 1, restarting in"));
  EXPECT_THAT(launch.output(), HasSubstr("no restarts left (required)"));
}

TEST(LaunchCommandTest, NonRequiredFailureExitsZero) {
  TempDir dir;
  LaunchProcess launch({dir.Write("optional.yaml", R"(components:
  - {name: optional, executable: sh, args: [-c, "exit 5"], required: false}
  - {name: main, executable: sh, args: [-c, "echo done"]}
)")});
  EXPECT_EQ(launch.Wait(), 0) << launch.output();
  EXPECT_THAT(launch.output(), HasSubstr("[main] done"));
}

TEST(LaunchCommandTest, MissingExecutableIsAClearError) {
  TempDir dir;
  LaunchProcess launch({dir.Write("missing.yaml", R"(components:
  - {name: sim, executable: mqa-no-such-node}
)")});
  EXPECT_EQ(launch.Wait(), 2) << launch.output();
  EXPECT_THAT(launch.output(),
              HasSubstr("[launch] sim: executable 'mqa-no-such-node' not found in " + BinDir() +
                        " or PATH"));
}

TEST(LaunchCommandTest, MalformedFileNamesLineAndExitsNonZero) {
  TempDir dir;
  const std::string path = dir.Write("bad.yaml", R"(domain_id: 3
components:
  - name: sim
    executable: sh
    restart: sometimes
)");
  LaunchProcess launch({path});
  EXPECT_EQ(launch.Wait(), 2);
  EXPECT_THAT(launch.output(), HasSubstr("mqa launch: " + path +
                                         ":5: key 'components[0].restart': expected "
                                         "never|on-failure|always, got 'sometimes'"));
}

TEST(LaunchCommandTest, UsageErrors) {
  EXPECT_EQ(RunLaunchCommand({}), 2);
  EXPECT_EQ(RunLaunchCommand({"--bogus"}), 2);
  EXPECT_EQ(RunLaunchCommand({"a.yaml", "b.yaml"}), 2);
  EXPECT_EQ(RunLaunchCommand({"a.yaml", "--bin-dir"}), 2);
  EXPECT_EQ(RunLaunchCommand({"/nonexistent/launch.yaml"}), 2);
  EXPECT_EQ(RunLaunchCommand({"--help"}), 0);
}

TEST(LaunchCommandTest, DryRunPrintsThePlanAndStartsNothing) {
  TempDir dir;
  const std::string marker = dir.Write("marker", "");
  const std::string path = dir.Write("plan.yaml",
                                     "domain_id: 5\ncomponents:\n"
                                     "  - {name: a, executable: sh, args: [-c, 'rm " +
                                         marker +
                                         "']}\n"
                                         "  - {name: b, executable: mqa-not-built}\n");
  testing::internal::CaptureStdout();
  const int code = RunLaunchCommand({path, "--dry-run", "--bin-dir", "/nonexistent"});
  const std::string out = testing::internal::GetCapturedStdout();
  EXPECT_EQ(code, 0);
  EXPECT_THAT(out, HasSubstr("domain_id: 5"));
  EXPECT_THAT(out, HasSubstr("  - a: sh '-c' 'rm "));
  EXPECT_THAT(out, HasSubstr("  b: NOT FOUND"));
  EXPECT_EQ(access(marker.c_str(), F_OK), 0) << "a dry run started a component";
}

// dds_security_dir reaches every child as an absolute MQA_DDS_SECURITY_DIR (overriding an
// inherited one); a directory that lacks a component's files stops the launch naming the file.
TEST(LaunchCommandTest, SecurityDirIsPassedToEveryChildAndChecked) {
  TempDir dir;
  const std::string certs = dir.Write("probe", "");  // the directory is the TempDir itself
  const std::string certs_dir = certs.substr(0, certs.rfind('/'));
  for (const char* f : {"identity_ca.cert.pem", "permissions_ca.cert.pem", "governance.p7s",
                        "permissions.p7s", "default.cert.pem", "default.key.pem"}) {
    dir.Write(f, "x\n");
  }
  const std::string path = dir.Write("secure.yaml", "dds_security_dir: " + certs_dir + "/./" +
                                                        "\ncomponents:\n"
                                                        "  - {name: a, executable: sh, args: [-c, "
                                                        "'echo dir=$MQA_DDS_SECURITY_DIR']}\n"
                                                        "  - {name: b, executable: sh, args: [-c, "
                                                        "'echo dir=$MQA_DDS_SECURITY_DIR']}\n");
  setenv("MQA_DDS_SECURITY_DIR", "/inherited/elsewhere", 1);
  {
    LaunchProcess launch({path});
    EXPECT_EQ(launch.Wait(), 0) << launch.output();
    EXPECT_THAT(launch.output(), HasSubstr("[a] dir=" + certs_dir + "/\n"));
    EXPECT_THAT(launch.output(), HasSubstr("[b] dir=" + certs_dir + "/\n"));
  }
  unsetenv("MQA_DDS_SECURITY_DIR");
  std::remove((certs_dir + "/governance.p7s").c_str());
  LaunchProcess missing({path});
  EXPECT_EQ(missing.Wait(), 2) << missing.output();
  EXPECT_THAT(missing.output(), HasSubstr(path +
                                          ": dds_security_dir: dds.security.governance: "
                                          "cannot read '" +
                                          certs_dir + "/governance.p7s'"));
  EXPECT_THAT(missing.output(), Not(HasSubstr("[a]")));
  EXPECT_EQ(RunLaunchCommand({path, "--dds-security-dir"}), 2);
}

TEST(LaunchCommandTest, DemoLaunchFileIsValid) {
  const char* source_dir = std::getenv("MQA_SOURCE_DIR");
  ASSERT_NE(source_dir, nullptr);
  testing::internal::CaptureStdout();
  const int code =
      RunLaunchCommand({std::string(source_dir) + "/deploy/launch/demo.yaml", "--dry-run"});
  const std::string out = testing::internal::GetCapturedStdout();
  EXPECT_EQ(code, 0);
  EXPECT_THAT(out, HasSubstr("mqa-sim-node"));
  EXPECT_THAT(out, HasSubstr("mqa-ur-driver-node"));
}

}  // namespace
}  // namespace mqa::cli
