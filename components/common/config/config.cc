#include "components/common/config/config.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace mqa {

namespace {
std::string Scalar(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a mapping";
  return "nothing";
}

// Throws for the first key that appears twice in one mapping (yaml-cpp keeps both and a
// lookup would silently take the first).
void RejectDuplicateKeys(const YAML::Node& node, const std::string& source,
                         const std::string& key_path) {
  if (node.IsSequence()) {
    size_t i = 0;
    for (const auto& item : node) {
      RejectDuplicateKeys(item, source, key_path + "[" + std::to_string(i++) + "]");
    }
    return;
  }
  if (!node.IsMap()) return;
  std::map<std::string, int> first_line;
  for (const auto& kv : node) {
    const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "?";
    const std::string full = key_path.empty() ? key : key_path + "." + key;
    const int line = kv.first.Mark().line + 1;
    const auto [it, inserted] = first_line.emplace(key, line);
    if (!inserted) {
      throw ConfigError(source + ":" + std::to_string(line) + ": key '" + full +
                        "': duplicate key (first at line " + std::to_string(it->second) + ")");
    }
    RejectDuplicateKeys(kv.second, source, full);
  }
}
}  // namespace

ConfigReader ConfigReader::LoadFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw ConfigError(path + ": is a directory, not a configuration file");
  }
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open configuration file");
  std::stringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ConfigError(path + ": cannot read configuration file");
  ConfigReader reader = Parse(text.str(), path);
  // A file named on purpose that holds nothing is a mistake (a wrong or truncated file),
  // not a request for the defaults.
  if (reader.node_.IsNull() || !reader.node_.IsDefined() || reader.node_.size() == 0) {
    throw ConfigError(path + ":1: configuration file is empty (expected a mapping of keys)");
  }
  return reader;
}

ConfigReader ConfigReader::Parse(const std::string& yaml_text, const std::string& source_name) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source_name + ":" + std::to_string(e.mark.line + 1) +
                      ": malformed YAML: " + e.msg);
  }
  if (!root.IsNull() && !root.IsMap()) {
    throw ConfigError(source_name + ":" + std::to_string(root.Mark().line + 1) +
                      ": expected a mapping of keys at the top level");
  }
  RejectDuplicateKeys(root, source_name, "");
  return ConfigReader(root, source_name, "");
}

ConfigReader::ConfigReader(YAML::Node node, std::string source, std::string key_path)
    : node_(std::move(node)), source_(std::move(source)), key_path_(std::move(key_path)) {
  if (!node_.IsNull() && node_.IsDefined() && !node_.IsMap()) {
    throw ConfigError(Where(node_) + "key '" + key_path_ + "': expected a mapping, got " +
                      Scalar(node_));
  }
}

std::string ConfigReader::FullKey(const std::string& key) const {
  if (key.empty()) return key_path_;
  return key_path_.empty() ? key : key_path_ + "." + key;
}

std::string ConfigReader::Where(const YAML::Node& node) const {
  const YAML::Mark mark = node.IsDefined() ? node.Mark() : YAML::Mark::null_mark();
  if (mark.line < 0) return source_ + ": ";
  return source_ + ":" + std::to_string(mark.line + 1) + ": ";
}

void ConfigReader::Fail(const std::string& key, const std::string& what) const {
  const YAML::Node at = key.empty() ? node_ : Find(key);
  throw ConfigError(Where(at.IsDefined() ? at : node_) + "key '" + FullKey(key) + "': " + what);
}

YAML::Node ConfigReader::Find(const std::string& key) const {
  if (!node_.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  for (const auto& kv : node_) {
    if (kv.first.Scalar() == key) return kv.second;
  }
  return YAML::Node(YAML::NodeType::Undefined);
}

bool ConfigReader::Has(const std::string& key) const { return Find(key).IsDefined(); }

std::string ConfigReader::GetString(const std::string& key, std::optional<std::string> fallback) {
  read_.insert(key);
  const YAML::Node n = Find(key);
  if (!n.IsDefined() || n.IsNull()) {
    if (fallback) return *fallback;
    Fail(key, "required but missing");
  }
  if (!n.IsScalar()) Fail(key, "expected a string, got " + Scalar(n));
  return n.Scalar();
}

std::string ConfigReader::GetChoice(const std::string& key, const std::vector<std::string>& choices,
                                    std::optional<std::string> fallback) {
  const std::string value = GetString(key, std::move(fallback));
  for (const auto& c : choices) {
    if (c == value) return value;
  }
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : "|") + c;
  Fail(key, "expected " + list + ", got '" + value + "'");
}

double ConfigReader::GetDouble(const std::string& key, std::optional<double> fallback, double min,
                               double max) {
  read_.insert(key);
  const YAML::Node n = Find(key);
  if (!n.IsDefined() || n.IsNull()) {
    if (fallback) return *fallback;
    Fail(key, "required but missing");
  }
  double value = 0;
  try {
    if (!n.IsScalar()) throw YAML::Exception(YAML::Mark::null_mark(), "");
    value = n.as<double>();
  } catch (const YAML::Exception&) {
    Fail(key, "expected a number, got '" + Scalar(n) + "'");
  }
  if (!std::isfinite(value) || value < min || value > max) {
    std::ostringstream range;
    range << "expected a finite number in [" << min << ", " << max << "], got '" << Scalar(n)
          << "'";
    Fail(key, range.str());
  }
  return value;
}

int64_t ConfigReader::GetInt(const std::string& key, std::optional<int64_t> fallback, int64_t min,
                             int64_t max) {
  read_.insert(key);
  const YAML::Node n = Find(key);
  if (!n.IsDefined() || n.IsNull()) {
    if (fallback) return *fallback;
    Fail(key, "required but missing");
  }
  int64_t value = 0;
  try {
    if (!n.IsScalar()) throw YAML::Exception(YAML::Mark::null_mark(), "");
    value = n.as<int64_t>();
  } catch (const YAML::Exception&) {
    Fail(key, "expected an integer, got '" + Scalar(n) + "'");
  }
  if (value < min || value > max) {
    Fail(key, "expected an integer in [" + std::to_string(min) + ", " + std::to_string(max) +
                  "], got " + std::to_string(value));
  }
  return value;
}

bool ConfigReader::GetBool(const std::string& key, std::optional<bool> fallback) {
  read_.insert(key);
  const YAML::Node n = Find(key);
  if (!n.IsDefined() || n.IsNull()) {
    if (fallback) return *fallback;
    Fail(key, "required but missing");
  }
  try {
    if (!n.IsScalar()) throw YAML::Exception(YAML::Mark::null_mark(), "");
    return n.as<bool>();
  } catch (const YAML::Exception&) {
    Fail(key, "expected true or false, got '" + Scalar(n) + "'");
  }
}

std::vector<std::string> ConfigReader::GetStringList(
    const std::string& key, std::optional<std::vector<std::string>> fallback) {
  read_.insert(key);
  const YAML::Node n = Find(key);
  if (!n.IsDefined() || n.IsNull()) {
    if (fallback) return *fallback;
    Fail(key, "required but missing");
  }
  if (!n.IsSequence()) Fail(key, "expected a list of strings, got " + Scalar(n));
  std::vector<std::string> out;
  for (const auto& item : n) {
    if (!item.IsScalar()) Fail(key, "expected a list of strings, found " + Scalar(item));
    out.push_back(item.Scalar());
  }
  return out;
}

std::vector<double> ConfigReader::GetDoubleList(const std::string& key,
                                                std::optional<std::vector<double>> fallback) {
  read_.insert(key);
  const YAML::Node n = Find(key);
  if (!n.IsDefined() || n.IsNull()) {
    if (fallback) return *fallback;
    Fail(key, "required but missing");
  }
  if (!n.IsSequence()) Fail(key, "expected a list of numbers, got " + Scalar(n));
  std::vector<double> out;
  for (const auto& item : n) {
    try {
      out.push_back(item.as<double>());
    } catch (const YAML::Exception&) {
      Fail(key, "expected a list of numbers, found '" + Scalar(item) + "'");
    }
    if (!std::isfinite(out.back())) Fail(key, "expected finite numbers");
  }
  return out;
}

ConfigReader ConfigReader::Child(const std::string& key, bool required) {
  read_.insert(key);
  const YAML::Node n = Find(key);
  if (!n.IsDefined() || n.IsNull()) {
    if (required) Fail(key, "required but missing");
    return ConfigReader(YAML::Node(), source_, FullKey(key));
  }
  if (!n.IsMap()) Fail(key, "expected a mapping, got " + Scalar(n));
  return ConfigReader(n, source_, FullKey(key));
}

std::vector<ConfigReader> ConfigReader::ChildList(const std::string& key, bool required) {
  read_.insert(key);
  const YAML::Node n = Find(key);
  if (!n.IsDefined() || n.IsNull()) {
    if (required) Fail(key, "required but missing");
    return {};
  }
  if (!n.IsSequence()) Fail(key, "expected a list, got " + Scalar(n));
  std::vector<ConfigReader> out;
  size_t i = 0;
  for (const auto& item : n) {
    const std::string path = FullKey(key) + "[" + std::to_string(i++) + "]";
    if (!item.IsMap()) {
      throw ConfigError(Where(item) + "key '" + path + "': expected a mapping, got " +
                        Scalar(item));
    }
    out.emplace_back(item, source_, path);
  }
  return out;
}

std::vector<std::string> ConfigReader::Keys() const {
  std::vector<std::string> out;
  if (!node_.IsMap()) return out;
  for (const auto& kv : node_) out.push_back(kv.first.Scalar());
  return out;
}

void ConfigReader::Finish() const {
  if (!node_.IsMap()) return;
  for (const auto& kv : node_) {
    const std::string key = kv.first.Scalar();
    if (read_.count(key) == 0) {
      throw ConfigError(Where(kv.first) + "key '" + FullKey(key) + "': unknown key");
    }
  }
}

}  // namespace mqa
