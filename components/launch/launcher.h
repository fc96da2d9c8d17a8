#pragma once
// Launcher: runs the components of a LaunchFile, each as its own process in its own process
// group, until they are all done or a signal asks it to stop.
//
// - Each child gets the launcher's environment plus MQA_DOMAIN_ID=<domain_id> and its `env`,
//   stdin from /dev/null, and stdout/stderr through pipes; every line is written to the
//   launcher's out/err fd prefixed with "[name] ".
// - Restart policy per component (never | on-failure | always, at most max_restarts times),
//   the n-th restart delayed by restart_backoff_s * 2^(n-1), capped at 5 s.
// - SIGINT/SIGTERM (or RequestStop()): SIGTERM to every child's process group, SIGKILL after
//   shutdown_grace_s; a second signal kills at once.
// - A required component that fails for good (non-zero exit or killed by a signal, no restarts
//   left, or it cannot be spawned) stops all the others and makes Run() return 1.
// - Run() returns 0 when every component is done with none required failed, or after a clean
//   stop by signal; 2 when an executable cannot be found (nothing is started then).
// Single-threaded: one poll() loop over the child pipes and a self-pipe fed by the signal
// handlers; no busy waiting. Only one Launcher may Run() at a time in a process.

#include <memory>
#include <string>
#include <vector>

#include "components/launch/launch_file.h"

namespace mqa::launch {

struct LauncherOptions {
  // Where bare executable names are looked up first (then PATH). Empty: the directory of the
  // running binary (/proc/self/exe).
  std::string bin_dir;
  int out_fd = 1;       // children's stdout lines go here
  int err_fd = 2;       // children's stderr lines and the launcher's own "[launch] ..." events
  bool colour = false;  // ANSI-coloured prefixes
};

// Resolves `executable` the way the launcher does: a name containing '/' is used as is
// (relative to the working directory); a bare name is looked for in `bin_dir`, then in each
// directory of PATH. Returns the path of an executable regular file, or "" if none.
std::string ResolveExecutable(const std::string& executable, const std::string& bin_dir);

// Directory of the running binary (from /proc/self/exe), or "" if unknown.
std::string SelfBinDir();

class Launcher {
 public:
  Launcher(LaunchFile file, LauncherOptions options);
  ~Launcher();
  Launcher(const Launcher&) = delete;
  Launcher& operator=(const Launcher&) = delete;

  // Runs until done (see the header comment). Installs SIGINT/SIGTERM/SIGCHLD handlers and
  // ignores SIGPIPE while it runs, restoring the previous dispositions before returning.
  int Run();

  // Asks a running Run() to stop as on SIGTERM. Safe from another thread or a signal handler.
  void RequestStop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mqa::launch
