#include "components/launch/launcher.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "components/common/demand.h"

extern char** environ;

namespace mqa::launch {
namespace {

using Clock = std::chrono::steady_clock;

constexpr double kMaxBackoffS = 5.0;
constexpr std::size_t kMaxLineBytes = 16 * 1024;  // longer lines are split
constexpr unsigned char kStopByte = 0xFF;         // RequestStop(); other bytes are signals

// The write end of the running launcher's self-pipe, for the signal handlers.
std::atomic<int> g_wake_fd{-1};

void OnSignal(int signal_number) {
  const int saved_errno = errno;
  const int fd = g_wake_fd.load();
  if (fd >= 0) {
    const unsigned char byte = static_cast<unsigned char>(signal_number);
    [[maybe_unused]] ssize_t n = write(fd, &byte, 1);
  }
  errno = saved_errno;
}

void WriteAll(int fd, const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = write(fd, text.data() + done, text.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      return;  // the reader went away (SIGPIPE is ignored): drop the output
    }
    done += static_cast<std::size_t>(n);
  }
}

std::string SignalName(int signal_number) {
  const char* abbrev = sigabbrev_np(signal_number);
  return abbrev ? std::string("SIG") + abbrev : std::to_string(signal_number);
}

std::string DescribeStatus(int status) {
  if (WIFEXITED(status)) return "exited with code " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) {
    return "was killed by signal " + std::to_string(WTERMSIG(status)) + " (" +
           SignalName(WTERMSIG(status)) + ")";
  }
  return "ended with status " + std::to_string(status);
}

std::string FormatSeconds(double seconds) {
  std::ostringstream out;
  out << seconds << " s";
  return out.str();
}

bool IsExecutableFile(const std::string& path) {
  struct stat info {};
  return stat(path.c_str(), &info) == 0 && S_ISREG(info.st_mode) && access(path.c_str(), X_OK) == 0;
}

void SetNonBlocking(int fd) { fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) | O_NONBLOCK); }

// One captured output stream of a child: the read end of its pipe and the partial line.
struct Stream {
  int fd = -1;
  std::string partial;
};

struct Child {
  const ComponentSpec* spec = nullptr;
  std::string path;    // resolved executable
  std::string prefix;  // "[name] ", maybe coloured
  enum class State { kPending, kRunning, kDone } state = State::kPending;
  pid_t pid = -1;
  Clock::time_point start_at;
  int restarts = 0;
  Stream out;
  Stream err;
};

}  // namespace

std::string SelfBinDir() {
  char buffer[4096];
  const ssize_t n = readlink("/proc/self/exe", buffer, sizeof(buffer) - 1);
  if (n <= 0) return "";
  std::string path(buffer, static_cast<std::size_t>(n));
  const std::size_t slash = path.rfind('/');
  return slash == std::string::npos ? "" : path.substr(0, slash == 0 ? 1 : slash);
}

std::string ResolveExecutable(const std::string& executable, const std::string& bin_dir) {
  if (executable.empty()) return "";
  if (executable.find('/') != std::string::npos) {
    return IsExecutableFile(executable) ? executable : "";
  }
  if (!bin_dir.empty() && IsExecutableFile(bin_dir + "/" + executable)) {
    return bin_dir + "/" + executable;
  }
  const char* path_env = getenv("PATH");
  std::string search = path_env ? path_env : "/usr/local/bin:/usr/bin:/bin";
  std::size_t begin = 0;
  while (begin <= search.size()) {
    std::size_t end = search.find(':', begin);
    if (end == std::string::npos) end = search.size();
    std::string dir = search.substr(begin, end - begin);
    if (dir.empty()) dir = ".";
    const std::string candidate = dir + "/" + executable;
    if (IsExecutableFile(candidate)) return candidate;
    begin = end + 1;
  }
  return "";
}

struct Launcher::Impl {
  LaunchFile file;
  LauncherOptions options;
  int wake_read = -1;
  int wake_write = -1;
  std::vector<Child> children;
  bool stopping = false;
  bool killed = false;
  Clock::time_point kill_at;
  bool failed_required = false;

  void Log(const std::string& text) const { WriteAll(options.err_fd, "[launch] " + text + "\n"); }

  void EmitLines(const Child& child, Stream& stream, bool flush_partial) const {
    const int fd = &stream == &child.out ? options.out_fd : options.err_fd;
    std::string text;
    std::size_t begin = 0;
    while (true) {
      const std::size_t newline = stream.partial.find('\n', begin);
      if (newline == std::string::npos) break;
      text += child.prefix;
      text.append(stream.partial, begin, newline + 1 - begin);
      begin = newline + 1;
    }
    stream.partial.erase(0, begin);
    if (!stream.partial.empty() && (flush_partial || stream.partial.size() >= kMaxLineBytes)) {
      text += child.prefix + stream.partial + "\n";
      stream.partial.clear();
    }
    if (!text.empty()) WriteAll(fd, text);
  }

  // Reads what is available; on EOF flushes the partial line and closes the pipe.
  void ReadStream(const Child& child, Stream& stream) const {
    char buffer[4096];
    while (stream.fd >= 0) {
      const ssize_t n = read(stream.fd, buffer, sizeof(buffer));
      if (n > 0) {
        stream.partial.append(buffer, static_cast<std::size_t>(n));
        EmitLines(child, stream, false);
        continue;
      }
      if (n < 0 && errno == EINTR) continue;
      if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return;
      EmitLines(child, stream, true);  // EOF or error
      close(stream.fd);
      stream.fd = -1;
    }
  }

  void CloseStream(const Child& child, Stream& stream) const {
    if (stream.fd < 0) return;
    ReadStream(child, stream);
    if (stream.fd >= 0) {
      EmitLines(child, stream, true);
      close(stream.fd);
      stream.fd = -1;
    }
  }

  std::vector<std::string> ChildEnvironment(const ComponentSpec& spec) const {
    std::vector<std::string> env;
    auto overridden = [&](const char* entry) {
      const char* eq = std::strchr(entry, '=');
      const std::string key(entry, eq ? static_cast<std::size_t>(eq - entry) : std::strlen(entry));
      if (key == "MQA_DOMAIN_ID") return true;
      if (key == "MQA_DDS_SECURITY_DIR" && !file.dds_security_dir.empty()) return true;
      return std::any_of(spec.env.begin(), spec.env.end(),
                         [&](const auto& kv) { return kv.first == key; });
    };
    for (char** entry = environ; entry && *entry; ++entry) {
      if (!overridden(*entry)) env.emplace_back(*entry);
    }
    env.push_back("MQA_DOMAIN_ID=" + std::to_string(file.domain_id));
    if (!file.dds_security_dir.empty()) {
      env.push_back("MQA_DDS_SECURITY_DIR=" + file.dds_security_dir);
    }
    for (const auto& [key, value] : spec.env) env.push_back(key + "=" + value);
    return env;
  }

  // Starts `child`; returns false (and logs why) when the process could not be spawned.
  bool Spawn(Child& child) {
    const ComponentSpec& spec = *child.spec;
    int out_pipe[2];
    int err_pipe[2];
    if (pipe2(out_pipe, O_CLOEXEC) != 0) {
      Log(spec.name + ": cannot create a pipe: " + std::strerror(errno));
      return false;
    }
    if (pipe2(err_pipe, O_CLOEXEC) != 0) {
      Log(spec.name + ": cannot create a pipe: " + std::strerror(errno));
      close(out_pipe[0]);
      close(out_pipe[1]);
      return false;
    }

    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_adddup2(&actions, out_pipe[1], 1);
    posix_spawn_file_actions_adddup2(&actions, err_pipe[1], 2);
    posix_spawn_file_actions_addclosefrom_np(&actions, 3);  // nothing else leaks into children

    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    sigset_t empty;
    sigemptyset(&empty);
    sigset_t defaults;
    sigemptyset(&defaults);
    for (int s : {SIGINT, SIGTERM, SIGCHLD, SIGPIPE, SIGHUP, SIGQUIT}) sigaddset(&defaults, s);
    posix_spawnattr_setsigmask(&attr, &empty);
    posix_spawnattr_setsigdefault(&attr, &defaults);
    posix_spawnattr_setpgroup(&attr, 0);  // its own process group
    posix_spawnattr_setflags(
        &attr, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);

    std::vector<std::string> argv_strings;
    argv_strings.push_back(child.path);
    argv_strings.insert(argv_strings.end(), spec.args.begin(), spec.args.end());
    std::vector<char*> argv;
    for (std::string& s : argv_strings) argv.push_back(s.data());
    argv.push_back(nullptr);
    std::vector<std::string> env_strings = ChildEnvironment(spec);
    std::vector<char*> envp;
    for (std::string& s : env_strings) envp.push_back(s.data());
    envp.push_back(nullptr);

    pid_t pid = -1;
    const int rc = posix_spawn(&pid, child.path.c_str(), &actions, &attr, argv.data(), envp.data());
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attr);
    close(out_pipe[1]);
    close(err_pipe[1]);
    if (rc != 0) {
      close(out_pipe[0]);
      close(err_pipe[0]);
      Log(spec.name + ": cannot start " + child.path + ": " + std::strerror(rc));
      return false;
    }
    SetNonBlocking(out_pipe[0]);
    SetNonBlocking(err_pipe[0]);
    child.out.fd = out_pipe[0];
    child.err.fd = err_pipe[0];
    child.pid = pid;
    child.state = Child::State::kRunning;
    std::string message = spec.name + " started (pid " + std::to_string(pid) + ")";
    if (child.restarts > 0) message += ", restart " + std::to_string(child.restarts);
    Log(message);
    return true;
  }

  void FailForGood(const Child& child) {
    if (!child.spec->required) return;
    failed_required = true;
    if (!stopping) BeginStop(child.spec->name + " is required and failed");
  }

  void BeginStop(const std::string& reason) {
    if (stopping) return;
    stopping = true;
    int running = 0;
    for (Child& child : children) {
      if (child.state == Child::State::kPending) child.state = Child::State::kDone;
      if (child.state != Child::State::kRunning) continue;
      kill(-child.pid, SIGTERM);
      ++running;
    }
    kill_at = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                 std::chrono::duration<double>(file.shutdown_grace_s));
    if (running > 0) {
      Log(reason + ": stopping " + std::to_string(running) + " component(s) (SIGKILL after " +
          FormatSeconds(file.shutdown_grace_s) + ")");
    } else {
      Log(reason + ": stopping");
    }
  }

  void KillAll(const std::string& reason) {
    killed = true;
    for (Child& child : children) {
      if (child.state != Child::State::kRunning) continue;
      Log(child.spec->name + " " + reason + ", sending SIGKILL");
      kill(-child.pid, SIGKILL);
    }
  }

  void OnExit(Child& child, int status) {
    CloseStream(child, child.out);
    CloseStream(child, child.err);
    child.pid = -1;
    const ComponentSpec& spec = *child.spec;
    const std::string what = spec.name + " " + DescribeStatus(status);
    if (stopping) {
      child.state = Child::State::kDone;
      Log(what);
      return;
    }
    const bool success = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    const bool wants_restart = spec.restart == RestartPolicy::kAlways ||
                               (spec.restart == RestartPolicy::kOnFailure && !success);
    if (wants_restart && child.restarts < spec.max_restarts) {
      ++child.restarts;
      const double delay_s = std::min(
          kMaxBackoffS, file.restart_backoff_s * double(1 << std::min(child.restarts - 1, 20)));
      child.state = Child::State::kPending;
      child.start_at = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                          std::chrono::duration<double>(delay_s));
      Log(what + ", restarting in " + FormatSeconds(delay_s) + " (" +
          std::to_string(child.restarts) + "/" + std::to_string(spec.max_restarts) + ")");
      return;
    }
    child.state = Child::State::kDone;
    if (success) {
      Log(what);
      return;
    }
    std::string message = what;
    if (wants_restart) message += ", no restarts left";
    message += spec.required ? " (required)" : " (not required, the launch goes on)";
    Log(message);
    FailForGood(child);
  }

  void HandleWakeBytes() {
    unsigned char bytes[64];
    while (true) {
      const ssize_t n = read(wake_read, bytes, sizeof(bytes));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) return;
      for (ssize_t i = 0; i < n; ++i) {
        if (bytes[i] == SIGCHLD) continue;  // reaping happens every iteration
        const std::string source = bytes[i] == kStopByte ? std::string("stop requested")
                                                         : "received " + SignalName(bytes[i]);
        if (!stopping) {
          BeginStop(source);
        } else if (!killed) {
          KillAll("(" + source + " again)");
        }
      }
    }
  }

  void Reap() {
    for (Child& child : children) {
      if (child.state != Child::State::kRunning) continue;
      // Peek first (WNOWAIT): the zombie keeps its pid, so the group kill in OnExit cannot
      // hit a reused pid; then reap.
      siginfo_t info{};
      if (waitid(P_PID, static_cast<id_t>(child.pid), &info, WEXITED | WNOHANG | WNOWAIT) != 0 ||
          info.si_pid != child.pid) {
        continue;
      }
      kill(-child.pid, SIGKILL);  // whatever is left of its process group
      int status = 0;
      pid_t r;
      do {
        r = waitpid(child.pid, &status, 0);
      } while (r < 0 && errno == EINTR);
      if (r == child.pid) OnExit(child, status);
    }
  }

  int Loop() {
    const Clock::time_point t0 = Clock::now();
    for (Child& child : children) {
      child.start_at = t0 + std::chrono::duration_cast<Clock::duration>(
                                std::chrono::duration<double>(child.spec->start_delay_s));
    }
    std::vector<pollfd> fds;
    std::vector<std::pair<Child*, Stream*>> owners;
    while (true) {
      const Clock::time_point now = Clock::now();
      if (!stopping) {
        for (Child& child : children) {
          if (child.state != Child::State::kPending || child.start_at > now) continue;
          if (!Spawn(child)) {
            child.state = Child::State::kDone;
            FailForGood(child);
            if (stopping) break;
          }
        }
      }
      if (stopping && !killed && now >= kill_at) {
        KillAll("did not stop within " + FormatSeconds(file.shutdown_grace_s));
      }
      bool any_left = false;
      std::optional<Clock::time_point> deadline;
      for (const Child& child : children) {
        if (child.state == Child::State::kDone) continue;
        any_left = true;
        if (child.state == Child::State::kPending && !stopping) {
          deadline = deadline ? std::min(*deadline, child.start_at) : child.start_at;
        }
      }
      if (!any_left) break;
      if (stopping && !killed) deadline = deadline ? std::min(*deadline, kill_at) : kill_at;

      fds.clear();
      owners.clear();
      fds.push_back({wake_read, POLLIN, 0});
      owners.emplace_back(nullptr, nullptr);
      for (Child& child : children) {
        for (Stream* stream : {&child.out, &child.err}) {
          if (stream->fd < 0) continue;
          fds.push_back({stream->fd, POLLIN, 0});
          owners.emplace_back(&child, stream);
        }
      }
      int timeout_ms = -1;
      if (deadline) {
        const auto wait = std::chrono::ceil<std::chrono::milliseconds>(*deadline - Clock::now());
        timeout_ms = static_cast<int>(std::clamp<long long>(wait.count(), 0, 60'000));
      }
      const int ready = poll(fds.data(), fds.size(), timeout_ms);
      if (ready < 0 && errno != EINTR) {
        Log(std::string("poll failed: ") + std::strerror(errno));
        BeginStop("internal error");
        KillAll("(internal error)");
      }
      if (ready > 0) {
        for (std::size_t i = 1; i < fds.size(); ++i) {
          if (fds[i].revents != 0) ReadStream(*owners[i].first, *owners[i].second);
        }
        if (fds[0].revents != 0) HandleWakeBytes();
      }
      Reap();
    }
    // Nothing is running any more; close what a leftover grandchild may still hold.
    for (Child& child : children) {
      CloseStream(child, child.out);
      CloseStream(child, child.err);
    }
    return failed_required ? 1 : 0;
  }
};

Launcher::Launcher(LaunchFile file, LauncherOptions options) : impl_(std::make_unique<Impl>()) {
  impl_->file = std::move(file);
  impl_->options = std::move(options);
  int wake[2];
  if (pipe2(wake, O_CLOEXEC | O_NONBLOCK) != 0) {
    throw std::runtime_error(std::string("launcher: cannot create a pipe: ") +
                             std::strerror(errno));
  }
  impl_->wake_read = wake[0];
  impl_->wake_write = wake[1];
}

Launcher::~Launcher() {
  close(impl_->wake_read);
  close(impl_->wake_write);
}

void Launcher::RequestStop() {
  const unsigned char byte = kStopByte;
  [[maybe_unused]] ssize_t n = write(impl_->wake_write, &byte, 1);
}

int Launcher::Run() {
  Impl& impl = *impl_;
  const std::string bin_dir = impl.options.bin_dir.empty() ? SelfBinDir() : impl.options.bin_dir;
  impl.children.clear();
  impl.children.reserve(impl.file.components.size());
  bool missing = false;
  static constexpr int kColours[] = {32, 33, 34, 35, 36, 31};
  for (std::size_t i = 0; i < impl.file.components.size(); ++i) {
    const ComponentSpec& spec = impl.file.components[i];
    Child child;
    child.spec = &spec;
    child.path = ResolveExecutable(spec.executable, bin_dir);
    if (impl.options.colour) {
      child.prefix = "\033[" + std::to_string(kColours[i % std::size(kColours)]) + "m[" +
                     spec.name + "]\033[0m ";
    } else {
      child.prefix = "[" + spec.name + "] ";
    }
    if (child.path.empty()) {
      missing = true;
      impl.Log(
          spec.name + ": executable '" + spec.executable + "' not found" +
          (spec.executable.find('/') != std::string::npos
               ? std::string(" (or not executable)")
               : " in " + (bin_dir.empty() ? std::string("(no bin dir)") : bin_dir) + " or PATH"));
    }
    impl.children.push_back(std::move(child));
  }
  if (missing) {
    impl.Log("nothing started");
    return 2;
  }

  int expected = -1;
  MQA_DEMAND(g_wake_fd.compare_exchange_strong(expected, impl.wake_write));  // one at a time
  struct sigaction action {};
  action.sa_handler = OnSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART | SA_NOCLDSTOP;
  struct sigaction old_int {
  }, old_term{}, old_chld{}, old_pipe{};
  sigaction(SIGINT, &action, &old_int);
  sigaction(SIGTERM, &action, &old_term);
  sigaction(SIGCHLD, &action, &old_chld);
  struct sigaction ignore {};
  ignore.sa_handler = SIG_IGN;
  sigemptyset(&ignore.sa_mask);
  sigaction(SIGPIPE, &ignore, &old_pipe);
  // A caller may have blocked them (components/common/node/signals.h): the launcher needs them
  // delivered to this thread.
  sigset_t wanted;
  sigemptyset(&wanted);
  for (int s : {SIGINT, SIGTERM, SIGCHLD}) sigaddset(&wanted, s);
  sigset_t old_mask;
  pthread_sigmask(SIG_UNBLOCK, &wanted, &old_mask);

  impl.stopping = false;
  impl.killed = false;
  impl.failed_required = false;
  const int code = impl.Loop();

  pthread_sigmask(SIG_SETMASK, &old_mask, nullptr);
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
  sigaction(SIGCHLD, &old_chld, nullptr);
  sigaction(SIGPIPE, &old_pipe, nullptr);
  g_wake_fd.store(-1);
  impl.Log(code == 0 ? "all components done" : "failed: a required component failed");
  return code;
}

}  // namespace mqa::launch
