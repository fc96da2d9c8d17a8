#include "components/cli/launch_command.h"

#include <unistd.h>

#include <cstdlib>
#include <exception>
#include <filesystem>
#include <iostream>

#include "components/cli/cli11_parse.h"
#include "components/common/dds/security.h"
#include "components/launch/launch_file.h"
#include "components/launch/launcher.h"

namespace mqa::cli {
int RunLaunchCommand(const std::vector<std::string>& args) {
  std::string file_path, bin_dir, security_dir;
  bool dry_run = false;
  CLI::App app{
      "mqa launch: start every component of a launch file (YAML) as its own process, prefix\n"
      "their output with [name], restart them per their restart policy and stop them all on\n"
      "SIGINT/SIGTERM. Exit: 0 clean, 1 a required component failed, 2 usage, launch file or\n"
      "executable error.",
      "mqa launch"};
  app.add_option("FILE", file_path, "the launch file")->required();
  app.add_flag("--dry-run", dry_run, "validate FILE and print the plan without starting anything");
  app.add_option("--bin-dir", bin_dir,
                 "look up executables in DIR before PATH (default: the mqa binary's dir)");
  app.add_option("--dds-security-dir", security_dir,
                 "DDS Security for every component (MQA_DDS_SECURITY_DIR; overrides the file's "
                 "dds_security_dir; make one with deploy/security/make_certs.sh)")
      ->check([](const std::string& v) { return v.empty() ? "needs a directory" : ""; });
  if (const auto rc = ParseCommandLine(app, args)) return *rc;
  try {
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
