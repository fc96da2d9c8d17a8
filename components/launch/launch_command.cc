#include "components/launch/launch_command.h"

#include <unistd.h>

#include <cstdlib>
#include <exception>
#include <filesystem>
#include <iostream>

#include "components/common/dds/security.h"
#include "components/launch/launch_file.h"
#include "components/launch/launcher.h"

namespace mqa::cli {
namespace {

constexpr const char* kUsage =
    "usage: mqa launch FILE [--dry-run] [--bin-dir DIR] [--dds-security-dir DIR]\n"
    "  Starts every component of the launch file FILE (YAML) as its own process, prefixes\n"
    "  their output with [name], restarts them per their restart policy and stops them all\n"
    "  on SIGINT/SIGTERM.\n"
    "  --dry-run      validate FILE and print the plan without starting anything\n"
    "  --bin-dir DIR  look up executables in DIR before PATH (default: the mqa binary's dir)\n"
    "  --dds-security-dir DIR\n"
    "                 DDS Security for every component (MQA_DDS_SECURITY_DIR; overrides the\n"
    "                 file's dds_security_dir; make one with deploy/security/make_certs.sh)\n"
    "  exit: 0 clean, 1 a required component failed, 2 usage/launch file/executable error\n";

}  // namespace

int RunLaunchCommand(const std::vector<std::string>& args) {
  try {
    std::string file_path;
    std::string bin_dir;
    std::string security_dir;
    bool dry_run = false;
    for (std::size_t i = 0; i < args.size(); ++i) {
      const std::string& arg = args[i];
      if (arg == "--help" || arg == "-h") {
        std::cout << kUsage;
        return 0;
      } else if (arg == "--dry-run") {
        dry_run = true;
      } else if (arg == "--bin-dir") {
        if (i + 1 == args.size()) {
          std::cerr << "mqa launch: --bin-dir needs a directory\n" << kUsage;
          return 2;
        }
        bin_dir = args[++i];
      } else if (arg == "--dds-security-dir") {
        if (i + 1 == args.size() || args[i + 1].empty()) {
          std::cerr << "mqa launch: --dds-security-dir needs a directory\n" << kUsage;
          return 2;
        }
        security_dir = args[++i];
      } else if (!arg.empty() && arg[0] == '-') {
        std::cerr << "mqa launch: unknown option '" << arg << "'\n" << kUsage;
        return 2;
      } else if (file_path.empty()) {
        file_path = arg;
      } else {
        std::cerr << "mqa launch: unexpected argument '" << arg << "' (one FILE only)\n" << kUsage;
        return 2;
      }
    }
    if (file_path.empty()) {
      std::cerr << "mqa launch: missing launch FILE\n" << kUsage;
      return 2;
    }

    launch::LaunchFile file;
    try {
      file = launch::ParseLaunchFile(file_path);
    } catch (const std::invalid_argument& e) {
      std::cerr << "mqa launch: " << e.what() << "\n";
      return 2;
    }
    if (bin_dir.empty()) bin_dir = launch::SelfBinDir();
    if (!security_dir.empty()) file.dds_security_dir = security_dir;
    // Security: the file's (or the option's) directory, made absolute for the
    // children, else the one they inherit; every component's files are checked
    // now, so a missing certificate stops the launch naming it.
    if (!file.dds_security_dir.empty()) {
      file.dds_security_dir =
          std::filesystem::absolute(file.dds_security_dir).lexically_normal().string();
    }
    {
      dds::SecurityOptions security = dds::SecurityOptions::FromEnvironment();
      std::string origin = "MQA_DDS_SECURITY_DIR=" + security.dir;
      if (!file.dds_security_dir.empty()) {
        security.dir = file.dds_security_dir;
        origin = security_dir.empty() ? file.source + ": dds_security_dir"
                                      : std::string("--dds-security-dir");
      }
      if (!security.empty()) {
        try {
          for (const launch::ComponentSpec& c : file.components) {
            dds::ResolveSecurityFiles(security, c.name, origin);
          }
        } catch (const std::invalid_argument& e) {
          std::cerr << "mqa launch: " << e.what() << "\n";
          return 2;
        }
      }
    }

    if (dry_run) {
      std::cout << launch::FormatLaunchFile(file);
      std::cout << "executables (bin dir " << (bin_dir.empty() ? "unknown" : bin_dir)
                << ", then PATH):\n";
      for (const launch::ComponentSpec& c : file.components) {
        const std::string path = launch::ResolveExecutable(c.executable, bin_dir);
        std::cout << "  " << c.name << ": " << (path.empty() ? "NOT FOUND" : path) << "\n";
        if (path.empty()) {
          std::cerr << "mqa launch: warning: " << c.name << ": executable '" << c.executable
                    << "' not found\n";
        }
      }
      return 0;
    }

    launch::LauncherOptions options;
    options.bin_dir = bin_dir;
    options.colour = isatty(STDOUT_FILENO) && isatty(STDERR_FILENO) && !std::getenv("NO_COLOR");
    launch::Launcher launcher(std::move(file), options);
    return launcher.Run();
  } catch (const std::exception& e) {
    std::cerr << "mqa launch: " << e.what() << "\n";
    return 2;
  } catch (...) {
    std::cerr << "mqa launch: unknown error\n";
    return 2;
  }
}

}  // namespace mqa::cli
