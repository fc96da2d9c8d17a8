#include "components/launch/launcher.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <thread>

#include "components/launch/launch_file.h"

namespace mqa::launch {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

int Count(const std::string& text, const std::string& needle) {
  int n = 0;
  for (std::size_t at = text.find(needle); at != std::string::npos;
       at = text.find(needle, at + needle.size())) {
    ++n;
  }
  return n;
}

// A file in /tmp that is deleted on close, read back as a whole.
class CaptureFile {
 public:
  CaptureFile() : file_(std::tmpfile()) {}
  ~CaptureFile() { std::fclose(file_); }
  int fd() const { return fileno(file_); }
  std::string Read() const {
    std::string text;
    char buffer[4096];
    for (off_t offset = 0;;) {
      const ssize_t n = pread(fd(), buffer, sizeof(buffer), offset);
      if (n <= 0) break;
      text.append(buffer, static_cast<std::size_t>(n));
      offset += n;
    }
    return text;
  }

 private:
  std::FILE* file_;
};

ComponentSpec Shell(const std::string& name, const std::string& script) {
  ComponentSpec spec;
  spec.name = name;
  spec.executable = "/bin/sh";
  spec.args = {"-c", script};
  return spec;
}

struct Result {
  int code = -1;
  std::string out;
  std::string err;
};

Result RunLaunch(LaunchFile file) {
  CaptureFile out;
  CaptureFile err;
  LauncherOptions options;
  options.out_fd = out.fd();
  options.err_fd = err.fd();
  file.restart_backoff_s = 0.01;
  Launcher launcher(std::move(file), options);
  Result result;
  result.code = launcher.Run();
  result.out = out.Read();
  result.err = err.Read();
  return result;
}

TEST(LauncherTest, PrefixesLinesAndSetsEnvironment) {
  ASSERT_EQ(setenv("MQA_LAUNCH_TEST_INHERITED", "inherited", 1), 0);
  ASSERT_EQ(setenv("MQA_DOMAIN_ID", "999", 1), 0);  // the file's domain id wins
  LaunchFile file;
  file.domain_id = 42;
  ComponentSpec spec = Shell("talker",
                             "echo one; echo \"domain=$MQA_DOMAIN_ID key=$KEY "
                             "inherited=$MQA_LAUNCH_TEST_INHERITED\"; echo oops >&2; "
                             "printf 'no newline'");
  spec.env = {{"KEY", "value with spaces"}};
  file.components.push_back(spec);
  const Result result = RunLaunch(file);
  unsetenv("MQA_DOMAIN_ID");
  EXPECT_EQ(result.code, 0);
  EXPECT_EQ(result.out,
            "[talker] one\n"
            "[talker] domain=42 key=value with spaces inherited=inherited\n"
            "[talker] no newline\n");
  EXPECT_THAT(result.err, HasSubstr("[talker] oops\n"));
  EXPECT_THAT(result.err, HasSubstr("[launch] talker started (pid "));
  EXPECT_THAT(result.err, HasSubstr("[launch] talker exited with code 0\n"));
}

TEST(LauncherTest, ChildStdinIsDevNull) {
  LaunchFile file;
  file.components.push_back(Shell("reader", "if read line; then echo got; else echo eof; fi"));
  const Result result = RunLaunch(file);
  EXPECT_EQ(result.code, 0);
  EXPECT_EQ(result.out, "[reader] eof\n");
}

TEST(LauncherTest, OnFailureRestartsExactlyMaxTimesThenRequiredFails) {
  LaunchFile file;
  ComponentSpec spec = Shell("flaky", "echo run; exit 1");
  spec.restart = RestartPolicy::kOnFailure;
  spec.max_restarts = 2;
  spec.required = true;
  file.components.push_back(spec);
  const Result result = RunLaunch(file);
  EXPECT_NE(result.code, 0);
  EXPECT_EQ(Count(result.out, "[flaky] run\n"), 3);  // the first run and two restarts
  EXPECT_THAT(result.err, HasSubstr("[launch] flaky exited with code 1, restarting in"));
  EXPECT_THAT(result.err, HasSubstr("(1/2)"));
  EXPECT_THAT(result.err, HasSubstr("(2/2)"));
  EXPECT_THAT(result.err, Not(HasSubstr("(3/2)")));
  EXPECT_THAT(result.err,
              HasSubstr("[launch] flaky exited with code 1, no restarts left (required)"));
}

TEST(LauncherTest, OnFailureDoesNotRestartASuccess) {
  LaunchFile file;
  ComponentSpec spec = Shell("ok", "echo run");
  spec.restart = RestartPolicy::kOnFailure;
  file.components.push_back(spec);
  const Result result = RunLaunch(file);
  EXPECT_EQ(result.code, 0);
  EXPECT_EQ(Count(result.out, "[ok] run\n"), 1);
}

TEST(LauncherTest, AlwaysRestartsAfterSuccessToo) {
  LaunchFile file;
  ComponentSpec spec = Shell("loop", "echo run");
  spec.restart = RestartPolicy::kAlways;
  spec.max_restarts = 2;
  file.components.push_back(spec);
  const Result result = RunLaunch(file);
  EXPECT_EQ(result.code, 0);
  EXPECT_EQ(Count(result.out, "[loop] run\n"), 3);
}

TEST(LauncherTest, CrashBySignalCountsAsFailure) {
  LaunchFile file;
  ComponentSpec spec = Shell("crasher", "echo run; kill -USR1 $$");
  spec.restart = RestartPolicy::kOnFailure;
  spec.max_restarts = 1;
  file.components.push_back(spec);
  const Result result = RunLaunch(file);
  EXPECT_EQ(result.code, 1);
  EXPECT_EQ(Count(result.out, "[crasher] run\n"), 2);
  EXPECT_THAT(result.err, HasSubstr("crasher was killed by signal 10 (SIGUSR1)"));
}

TEST(LauncherTest, NonRequiredFailureDoesNotFailTheLaunch) {
  LaunchFile file;
  ComponentSpec bad = Shell("optional", "echo run; exit 7");
  bad.required = false;
  bad.restart = RestartPolicy::kOnFailure;
  bad.max_restarts = 1;
  file.components.push_back(bad);
  file.components.push_back(Shell("main", "echo done"));
  const Result result = RunLaunch(file);
  EXPECT_EQ(result.code, 0);
  EXPECT_EQ(Count(result.out, "[optional] run\n"), 2);
  EXPECT_THAT(result.out, HasSubstr("[main] done\n"));
  EXPECT_THAT(result.err, HasSubstr("optional exited with code 7, no restarts left (not required"));
}

TEST(LauncherTest, RequiredFailureStopsTheOthers) {
  LaunchFile file;
  file.components.push_back(Shell("server", "exec sleep 1000"));
  file.components.push_back(Shell("broken", "exit 4"));
  const Result result = RunLaunch(file);  // returns only once `server` is gone
  EXPECT_EQ(result.code, 1);
  EXPECT_THAT(result.err, HasSubstr("broken exited with code 4 (required)"));
  EXPECT_THAT(result.err, HasSubstr("broken is required and failed: stopping 1 component(s)"));
  EXPECT_THAT(result.err, HasSubstr("server was killed by signal 15 (SIGTERM)"));
}

TEST(LauncherTest, StartDelayOrdersStarts) {
  LaunchFile file;
  ComponentSpec late = Shell("late", "true");
  late.start_delay_s = 0.2;
  file.components.push_back(late);
  file.components.push_back(Shell("early", "true"));
  const Result result = RunLaunch(file);
  EXPECT_EQ(result.code, 0);
  const std::size_t early = result.err.find("early started");
  const std::size_t later = result.err.find("late started");
  ASSERT_NE(early, std::string::npos);
  ASSERT_NE(later, std::string::npos);
  EXPECT_LT(early, later);
}

TEST(LauncherTest, MissingExecutableStartsNothing) {
  LaunchFile file;
  file.components.push_back(Shell("fine", "echo should-not-run"));
  ComponentSpec missing;
  missing.name = "ghost";
  missing.executable = "mqa-no-such-node";
  file.components.push_back(missing);
  const Result result = RunLaunch(file);
  EXPECT_EQ(result.code, 2);
  EXPECT_EQ(result.out, "");
  EXPECT_THAT(result.err, HasSubstr("ghost: executable 'mqa-no-such-node' not found in "));
  EXPECT_THAT(result.err, HasSubstr("or PATH"));
  EXPECT_THAT(result.err, Not(HasSubstr("started (pid")));
}

// Runs the launcher in a thread; the child's stdout goes through a pipe this test reads, so
// it can request the stop once the child is ready.
Result RunUntilReadyThenStop(LaunchFile file) {
  int pipe_fds[2];
  EXPECT_EQ(pipe2(pipe_fds, O_CLOEXEC), 0);
  CaptureFile err;
  LauncherOptions options;
  options.out_fd = pipe_fds[1];
  options.err_fd = err.fd();
  Launcher launcher(std::move(file), options);
  Result result;
  std::thread runner([&] {
    result.code = launcher.Run();
    close(pipe_fds[1]);
  });
  char buffer[256];
  bool stop_sent = false;
  while (true) {
    const ssize_t n = read(pipe_fds[0], buffer, sizeof(buffer));
    if (n <= 0) break;
    result.out.append(buffer, static_cast<std::size_t>(n));
    if (!stop_sent && result.out.find("ready\n") != std::string::npos) {
      launcher.RequestStop();
      stop_sent = true;
    }
  }
  runner.join();
  close(pipe_fds[0]);
  result.err = err.Read();
  return result;
}

TEST(LauncherTest, RequestStopTerminatesChildrenGracefully) {
  LaunchFile file;
  file.components.push_back(
      Shell("svc", "trap 'echo got-term; exit 0' TERM; echo ready; while :; do sleep 0.05; done"));
  const Result result = RunUntilReadyThenStop(file);
  EXPECT_EQ(result.code, 0);
  EXPECT_THAT(result.out, HasSubstr("[svc] got-term\n"));
  EXPECT_THAT(result.err, HasSubstr("stop requested: stopping 1 component(s)"));
  EXPECT_THAT(result.err, HasSubstr("svc exited with code 0"));
}

TEST(LauncherTest, KillsAfterTheGracePeriod) {
  LaunchFile file;
  file.shutdown_grace_s = 0.1;
  // The ignored SIGTERM is inherited by `sleep` too.
  file.components.push_back(
      Shell("stubborn", "trap '' TERM; echo ready; while :; do sleep 0.05; done"));
  const Result result = RunUntilReadyThenStop(file);
  EXPECT_EQ(result.code, 0);  // a stop by request is a clean shutdown
  EXPECT_THAT(result.err, HasSubstr("stubborn did not stop within 0.1 s, sending SIGKILL"));
  EXPECT_THAT(result.err, HasSubstr("stubborn was killed by signal 9 (SIGKILL)"));
}

// The CLI's mains block SIGINT/SIGTERM (components/common/node/signals.h); the launcher still
// sees them. The child signals its parent, this test process.
TEST(LauncherTest, HandlesSigtermEvenWhenTheCallerBlockedIt) {
  sigset_t term;
  sigemptyset(&term);
  sigaddset(&term, SIGTERM);
  ASSERT_EQ(pthread_sigmask(SIG_BLOCK, &term, nullptr), 0);
  LaunchFile file;
  file.components.push_back(Shell(
      "svc", "trap 'echo got-term; exit 0' TERM; kill -TERM $PPID; while :; do sleep 0.05; done"));
  const Result result = RunLaunch(file);
  sigset_t pending;
  sigpending(&pending);
  EXPECT_FALSE(sigismember(&pending, SIGTERM));
  ASSERT_EQ(pthread_sigmask(SIG_UNBLOCK, &term, nullptr), 0);
  EXPECT_EQ(result.code, 0);
  EXPECT_THAT(result.err, HasSubstr("received SIGTERM: stopping 1 component(s)"));
  EXPECT_THAT(result.out, HasSubstr("[svc] got-term\n"));
}

TEST(ResolveExecutableTest, BinDirFirstThenPath) {
  char dir_template[] = "/tmp/mqa_launch_test_XXXXXX";
  const char* dir = mkdtemp(dir_template);
  ASSERT_NE(dir, nullptr);
  const std::string tool = std::string(dir) + "/sh";
  std::ofstream(tool) << "#!/bin/sh\n";
  ASSERT_EQ(chmod(tool.c_str(), 0755), 0);
  const std::string plain = std::string(dir) + "/not-executable";
  std::ofstream(plain) << "data\n";

  EXPECT_EQ(ResolveExecutable("sh", dir), tool);
  const std::string from_path = ResolveExecutable("sh", "/nonexistent");
  EXPECT_FALSE(from_path.empty());
  EXPECT_NE(from_path, tool);
  EXPECT_EQ(ResolveExecutable("not-executable", dir), "");
  EXPECT_EQ(ResolveExecutable(plain, ""), "");
  EXPECT_EQ(ResolveExecutable(tool, "/nonexistent"), tool);
  EXPECT_EQ(ResolveExecutable("mqa-no-such-node", dir), "");
  EXPECT_EQ(ResolveExecutable("", dir), "");

  unlink(tool.c_str());
  unlink(plain.c_str());
  rmdir(dir);
}

TEST(ResolveExecutableTest, SelfBinDirHoldsThisTest) {
  const std::string dir = SelfBinDir();
  ASSERT_FALSE(dir.empty());
  EXPECT_EQ(ResolveExecutable("launcher_test", dir), dir + "/launcher_test");
}

}  // namespace
}  // namespace mqa::launch
