#pragma once
// A small argument parser for mqa subcommands: flags are declared up front, so
// an unknown or malformed flag is an error naming it.

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace mqa::cli {

class CliArgs {
 public:
  // value_flags take a value (--timeout 5 or --timeout=5); bool_flags do not.
  // Throws std::invalid_argument for an unknown flag or a missing value.
  CliArgs(const std::vector<std::string>& args, const std::set<std::string>& value_flags,
          const std::set<std::string>& bool_flags);

  bool Has(const std::string& flag) const;
  std::string Get(const std::string& flag, const std::string& fallback) const;
  double GetDouble(const std::string& flag, double fallback, double min, double max) const;
  int64_t GetInt(const std::string& flag, int64_t fallback, int64_t min, int64_t max) const;
  const std::vector<std::string>& positional() const { return positional_; }

 private:
  std::map<std::string, std::string> values_;
  std::set<std::string> bools_;
  std::vector<std::string> positional_;
};

}  // namespace mqa::cli
