#pragma once
// Helpers for the system tests that run components as separate processes and
// talk to them over DDS: a child process stopped with SIGTERM (or killed), and a
// thread-safe sample log to wait on with a predicate (never a fixed sleep).

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

extern char** environ;

namespace mqa::systest {

// A file of the source tree (MQA_SOURCE_DIR, set by mqa_cc_test).
inline std::string Source(const std::string& relative) {
  return std::string(std::getenv("MQA_SOURCE_DIR")) + "/" + relative;
}

// The shipped config `relative` (e.g. "deploy/perception.yaml") with the one line that starts
// with `from` replaced by `to`, written to `out`; returns `out`. A test runs the shipped file
// with one setting changed (the ground-truth backend, the graph planner). Throws unless exactly
// one line starts with `from` (the shipped file changed: the test must follow it).
inline std::string ShippedConfigWith(const std::string& relative, const std::string& from,
                                     const std::string& to, const std::filesystem::path& out) {
  std::ifstream in(Source(relative));
  if (!in) throw std::runtime_error("cannot read " + Source(relative));
  std::ostringstream text;
  int found = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(from, 0) == 0) {
      line = to;
      ++found;
    }
    text << line << "\n";
  }
  if (found != 1) {
    throw std::runtime_error(relative + ": expected the line '" + from + "' once, found it " +
                             std::to_string(found) + " times");
  }
  std::ofstream(out) << text.str();
  return out.string();
}

// A component binary from MQA_BIN_DIR, started at construction, stopped at destruction.
class Process {
 public:
  explicit Process(const std::string& name, std::vector<std::string> args = {}) {
    const std::string exe = std::string(std::getenv("MQA_BIN_DIR")) + "/" + name;
    std::vector<char*> argv{const_cast<char*>(exe.c_str())};
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    EXPECT_EQ(posix_spawn(&pid_, exe.c_str(), nullptr, nullptr, argv.data(), environ), 0) << exe;
  }
  ~Process() { Stop(); }
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  // SIGTERM (or `signal`); returns the exit code (0 = clean shutdown, 128 + n: killed by n).
  int Stop(int signal = SIGTERM) {
    if (pid_ <= 0) return exit_code_;
    kill(pid_, signal);
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
    exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return exit_code_;
  }
  bool Alive() const { return pid_ > 0 && kill(pid_, 0) == 0; }

 private:
  pid_t pid_ = -1;
  int exit_code_ = -1;
};

// Every sample received, to wait on.
template <class T>
class Latest {
 public:
  void Set(const T& t) {
    std::lock_guard<std::mutex> lock(m_);
    items_.push_back(t);
    cv_.notify_all();
  }
  // The first sample matching pred, waiting up to timeout_s for it.
  std::optional<T> WaitFor(const std::function<bool(const T&)>& pred, double timeout_s) {
    std::unique_lock<std::mutex> lock(m_);
    std::optional<T> found;
    cv_.wait_for(lock, std::chrono::duration<double>(timeout_s), [&] {
      for (const T& t : items_) {
        if (pred(t)) {
          found = t;
          return true;
        }
      }
      return false;
    });
    return found;
  }
  std::vector<T> All() {
    std::lock_guard<std::mutex> lock(m_);
    return items_;
  }

 private:
  std::mutex m_;
  std::condition_variable cv_;
  std::vector<T> items_;
};

}  // namespace mqa::systest
