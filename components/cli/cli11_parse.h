#pragma once
// The one way our CLI11 front-ends parse their arguments (argv order, after the
// subcommand words):
//   if (const auto rc = ParseCommandLine(app, args)) return *rc;
// Returns the exit code to return at once (0 after --help, 2 after a usage error,
// CLI11's message printed), or nullopt to go on. An unknown argument is named even when a
// required one is missing too (CLI11 alone reports only the missing one: `--sed 1` would say
// "--seed is required"), and extra arguments are listed in the order given.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <optional>
#include <string>
#include <vector>

namespace mqa::cli {

inline std::optional<int> ParseCommandLine(CLI::App& app, const std::vector<std::string>& args) {
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 pops from the back
  try {
    app.parse(reversed);
  } catch (const CLI::ParseError& e) {
    std::vector<std::string> extra = app.remaining(true);
    if (!extra.empty() && (dynamic_cast<const CLI::RequiredError*>(&e) != nullptr ||
                           dynamic_cast<const CLI::ExtrasError*>(&e) != nullptr)) {
      // ExtrasError joins its list backwards (it expects CLI11's internal order).
      std::reverse(extra.begin(), extra.end());
      return app.exit(CLI::ExtrasError(extra)) == 0 ? 0 : 2;
    }
    return app.exit(e) == 0 ? 0 : 2;
  }
  return std::nullopt;
}

}  // namespace mqa::cli
