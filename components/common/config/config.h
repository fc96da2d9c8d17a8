#pragma once
// Configuration files are data (YAML under deploy/), validated at load. A
// ConfigReader reads one YAML mapping; every error names the file, the line
// and the full key path, e.g.
//   deploy/sim.yaml:7: key 'sim.camera.width': expected an integer >= 1, got 'wide'
// and Finish() rejects any key that was not read (a typo is an error, not a
// silently ignored setting).

#include <yaml-cpp/yaml.h>

#include <limits>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace mqa {

class ConfigError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

class ConfigReader {
 public:
  // Throws ConfigError for a missing file, a directory, an empty file (nothing but
  // comments), malformed YAML or a duplicate key (with the line and key).
  static ConfigReader LoadFile(const std::string& path);
  // Empty text reads as an empty mapping; a duplicate key throws (line and key).
  static ConfigReader Parse(const std::string& yaml_text, const std::string& source_name);

  // `node` must be a mapping (or null, read as empty).
  ConfigReader(YAML::Node node, std::string source, std::string key_path);

  bool Has(const std::string& key) const;

  std::string GetString(const std::string& key, std::optional<std::string> fallback = {});
  // One of `choices`; the message lists them.
  std::string GetChoice(const std::string& key, const std::vector<std::string>& choices,
                        std::optional<std::string> fallback = {});
  double GetDouble(const std::string& key, std::optional<double> fallback = {},
                   double min = -std::numeric_limits<double>::infinity(),
                   double max = std::numeric_limits<double>::infinity());
  int64_t GetInt(const std::string& key, std::optional<int64_t> fallback = {},
                 int64_t min = std::numeric_limits<int64_t>::min(),
                 int64_t max = std::numeric_limits<int64_t>::max());
  bool GetBool(const std::string& key, std::optional<bool> fallback = {});
  std::vector<std::string> GetStringList(const std::string& key,
                                         std::optional<std::vector<std::string>> fallback = {});
  std::vector<double> GetDoubleList(const std::string& key,
                                    std::optional<std::vector<double>> fallback = {});

  // A nested mapping; an absent key gives an empty reader when `required` is false.
  ConfigReader Child(const std::string& key, bool required = false);
  // A sequence of mappings.
  std::vector<ConfigReader> ChildList(const std::string& key, bool required = false);
  // Keys of this mapping in file order (for maps keyed by name).
  std::vector<std::string> Keys() const;

  // Throws for the first key of this mapping that was never read.
  void Finish() const;

  // "FILE:LINE: key 'PATH': WHAT" for the given key (or the mapping itself).
  [[noreturn]] void Fail(const std::string& key, const std::string& what) const;

  const std::string& source() const { return source_; }
  const std::string& key_path() const { return key_path_; }

 private:
  YAML::Node Find(const std::string& key) const;
  std::string FullKey(const std::string& key) const;
  std::string Where(const YAML::Node& node) const;

  YAML::Node node_;
  std::string source_;
  std::string key_path_;
  mutable std::set<std::string> read_;
};

}  // namespace mqa
