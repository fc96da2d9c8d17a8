#include "components/cli/launched_system.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <stdexcept>
#include <vector>

#include "components/launch/launch_file.h"

extern char** environ;

namespace mqa::cli {

LaunchedSystem::LaunchedSystem(const std::string& launch_path, const std::string& log_path)
    : log_path_(log_path) {
  try {
    domain_id_ = launch::ParseLaunchFile(launch_path).domain_id;
  } catch (const std::exception& e) {
    throw std::invalid_argument(std::string("--launch: ") + e.what());
  }
  // This binary again, as `mqa launch FILE`, its output in the log.
  std::vector<const char*> argv = {"mqa", "launch", launch_path.c_str(), nullptr};
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log_path.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  const int rc = posix_spawn(&pid_, "/proc/self/exe", &actions, nullptr,
                             const_cast<char* const*>(argv.data()), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    pid_ = -1;
    throw std::runtime_error("cannot start `mqa launch " + launch_path + "`");
  }
}

LaunchedSystem::~LaunchedSystem() { Stop(); }

void LaunchedSystem::Stop() {
  if (pid_ <= 0) return;
  kill(pid_, SIGINT);
  waitpid(pid_, nullptr, 0);
  pid_ = -1;
}

}  // namespace mqa::cli
