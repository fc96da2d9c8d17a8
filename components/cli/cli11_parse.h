#pragma once
// The one way our CLI11 front-ends parse their arguments (argv order, after the
// subcommand words):
//   if (const auto rc = ParseCommandLine(app, args)) return *rc;
// Returns the exit code to return at once (0 after --help, 2 after a usage error,
// CLI11's message printed), or nullopt to go on.

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

namespace mqa::cli {

inline std::optional<int> ParseCommandLine(CLI::App& app, const std::vector<std::string>& args) {
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 pops from the back
  try {
    app.parse(reversed);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  return std::nullopt;
}

}  // namespace mqa::cli
