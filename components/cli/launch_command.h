#pragma once
// `mqa launch FILE [--dry-run] [--bin-dir DIR]`: runs the components of a launch file
// (components/launch/launch_file.h) until they finish or SIGINT/SIGTERM stops them.
//
//   --dry-run      validate FILE and print the plan (resolved executables included); exit 0
//                  when the file is valid, even if an executable is not found (it says so)
//   --bin-dir DIR  look up bare executable names in DIR first (default: the directory of the
//                  running binary, i.e. build/bin), then PATH
//
// Exit codes: 0 clean (all exited 0, or stopped by signal), 1 a required component failed,
// 2 bad usage, bad launch file or executable not found.

#include <string>
#include <vector>

namespace mqa::cli {

// `args` are the words after `launch`. Prints to stdout/stderr, returns the exit code, throws
// nothing.
int RunLaunchCommand(const std::vector<std::string>& args);

}  // namespace mqa::cli
