#pragma once
// `mqa launch FILE` started in its own process for a command that needs the whole system
// (`mqa bench episode --launch`, `mqa eval qa --over-dds --launch`), stopped (SIGINT, then
// waited for) when the object goes. Its output goes to a log file.

#include <sys/types.h>

#include <string>

namespace mqa::cli {

class LaunchedSystem {
 public:
  // Throws std::invalid_argument naming the file when the launch file does not parse, and
  // std::runtime_error when the launcher cannot be started.
  LaunchedSystem(const std::string& launch_path, const std::string& log_path);
  ~LaunchedSystem();
  LaunchedSystem(const LaunchedSystem&) = delete;
  LaunchedSystem& operator=(const LaunchedSystem&) = delete;

  int domain_id() const { return domain_id_; }
  const std::string& log_path() const { return log_path_; }
  // SIGINT to the launcher (which stops its components) and waits for it; idempotent.
  void Stop();

 private:
  pid_t pid_ = -1;
  int domain_id_ = 0;
  std::string log_path_;
};

}  // namespace mqa::cli
