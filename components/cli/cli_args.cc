#include "components/cli/cli_args.h"

#include <cmath>
#include <stdexcept>

namespace mqa::cli {

CliArgs::CliArgs(const std::vector<std::string>& args, const std::set<std::string>& value_flags,
                 const std::set<std::string>& bool_flags) {
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a.size() < 3 || a.rfind("--", 0) != 0) {
      positional_.push_back(a);
      continue;
    }
    const size_t eq = a.find('=');
    const std::string name = a.substr(0, eq);
    if (value_flags.count(name)) {
      if (eq != std::string::npos) {
        values_[name] = a.substr(eq + 1);
      } else if (i + 1 < args.size()) {
        values_[name] = args[++i];
      } else {
        throw std::invalid_argument(name + ": missing value");
      }
    } else if (bool_flags.count(name) && eq == std::string::npos) {
      bools_.insert(name);
    } else {
      throw std::invalid_argument("unknown option '" + a + "'");
    }
  }
}

bool CliArgs::Has(const std::string& flag) const {
  return bools_.count(flag) > 0 || values_.count(flag) > 0;
}

std::string CliArgs::Get(const std::string& flag, const std::string& fallback) const {
  const auto it = values_.find(flag);
  return it == values_.end() ? fallback : it->second;
}

double CliArgs::GetDouble(const std::string& flag, double fallback, double min, double max) const {
  const auto it = values_.find(flag);
  if (it == values_.end()) return fallback;
  double v = 0;
  size_t used = 0;
  try {
    v = std::stod(it->second, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != it->second.size() || !std::isfinite(v) || v < min || v > max) {
    throw std::invalid_argument(flag + ": expected a number in [" + std::to_string(min) + ", " +
                                std::to_string(max) + "], got '" + it->second + "'");
  }
  return v;
}

int64_t CliArgs::GetInt(const std::string& flag, int64_t fallback, int64_t min, int64_t max) const {
  const auto it = values_.find(flag);
  if (it == values_.end()) return fallback;
  int64_t v = 0;
  size_t used = 0;
  try {
    v = std::stoll(it->second, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != it->second.size() || v < min || v > max) {
    throw std::invalid_argument(flag + ": expected an integer in [" + std::to_string(min) + ", " +
                                std::to_string(max) + "], got '" + it->second + "'");
  }
  return v;
}

}  // namespace mqa::cli
