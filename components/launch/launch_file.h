#pragma once
// A launch file (YAML) lists the components `mqa launch` starts, each as its own process.
//
//   domain_id: 42              # exported to every child as MQA_DOMAIN_ID (0..232)
//   shutdown_grace_s: 5.0      # optional: SIGTERM, then SIGKILL after this long
//   restart_backoff_s: 0.5     # optional: first restart delay, doubled per restart (cap 5 s)
//   dds_security_dir: DIR      # optional: DDS Security for every child (exported as
//                              # MQA_DDS_SECURITY_DIR, made absolute; relative to the
//                              # directory mqa is started from; deploy/security/make_certs.sh)
//   components:
//     - name: sim                      # [A-Za-z0-9_.-]+, unique; prefixes its log lines
//       executable: mqa-sim-node       # bare name: next to the mqa binary, then PATH
//       args: ["--config", "deploy/sim.yaml"]
//       env: {KEY: value}
//       restart: on-failure            # never (default) | on-failure | always
//       max_restarts: 3                # default 3
//       required: true                 # default true: its final failure fails the launch
//       start_delay_s: 0.0             # default 0
//
// Parsing is pure (no process is started, no executable is looked up). Every error throws
// std::invalid_argument "FILE:LINE: key 'components[1].restart': ..." (LINE is 1-based,
// component indices are 0-based).

#include <string>
#include <utility>
#include <vector>

namespace mqa::launch {

enum class RestartPolicy { kNever, kOnFailure, kAlways };

// "never", "on-failure", "always".
const char* RestartPolicyName(RestartPolicy policy);

struct ComponentSpec {
  std::string name;
  std::string executable;
  std::vector<std::string> args;
  // In file order; keys are valid environment variable names.
  std::vector<std::pair<std::string, std::string>> env;
  RestartPolicy restart = RestartPolicy::kNever;
  int max_restarts = 3;
  bool required = true;
  double start_delay_s = 0.0;
  int line = 0;  // 1-based line of the component's entry in the file
};

struct LaunchFile {
  std::string source;  // file path (or the name given to ParseLaunchText)
  int domain_id = 0;
  double shutdown_grace_s = 5.0;
  double restart_backoff_s = 0.5;
  std::string dds_security_dir;  // "" : children inherit MQA_DDS_SECURITY_DIR, if any
  std::vector<ComponentSpec> components;
};

inline constexpr int kMaxDomainId = 232;

// Reads and validates `path`. Throws std::invalid_argument (bad content or unreadable file).
LaunchFile ParseLaunchFile(const std::string& path);

// Validates YAML text; `source` names it in error messages.
LaunchFile ParseLaunchText(const std::string& text, const std::string& source);

// Human-readable plan (what --dry-run prints), one component per block.
std::string FormatLaunchFile(const LaunchFile& file);

}  // namespace mqa::launch
