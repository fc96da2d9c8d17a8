#include "components/launch/launch_file.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

namespace mqa::launch {
namespace {

// Everything a check needs to name the place of an error.
class Context {
 public:
  explicit Context(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void Fail(const YAML::Node& node, const std::string& key,
                         const std::string& what) const {
    Fail(LineOf(node), key, what);
  }
  [[noreturn]] void Fail(int line, const std::string& key, const std::string& what) const {
    std::ostringstream out;
    out << source_;
    if (line > 0) out << ":" << line;
    out << ": ";
    if (!key.empty()) out << "key '" << key << "': ";
    out << what;
    throw std::invalid_argument(out.str());
  }

  static int LineOf(const YAML::Node& node) {
    const YAML::Mark mark = node.Mark();
    return mark.is_null() ? 0 : mark.line + 1;
  }

 private:
  std::string source_;
};

std::string Describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null:
      return "null";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Scalar:
      return "'" + node.Scalar() + "'";
    default:
      return "nothing";
  }
}

std::string GetString(const Context& ctx, const YAML::Node& node, const std::string& key) {
  if (!node.IsScalar()) ctx.Fail(node, key, "expected a string, got " + Describe(node));
  return node.Scalar();
}

int GetInt(const Context& ctx, const YAML::Node& node, const std::string& key) {
  int value = 0;
  if (!node.IsScalar() || !YAML::convert<int>::decode(node, value)) {
    ctx.Fail(node, key, "expected an integer, got " + Describe(node));
  }
  return value;
}

double GetDouble(const Context& ctx, const YAML::Node& node, const std::string& key) {
  double value = 0.0;
  if (!node.IsScalar() || !YAML::convert<double>::decode(node, value) || !std::isfinite(value)) {
    ctx.Fail(node, key, "expected a number, got " + Describe(node));
  }
  return value;
}

double GetNonNegativeDouble(const Context& ctx, const YAML::Node& node, const std::string& key) {
  const double value = GetDouble(ctx, node, key);
  if (value < 0.0) ctx.Fail(node, key, "must be >= 0, got " + node.Scalar());
  return value;
}

bool GetBool(const Context& ctx, const YAML::Node& node, const std::string& key) {
  bool value = false;
  if (!node.IsScalar() || !YAML::convert<bool>::decode(node, value)) {
    ctx.Fail(node, key, "expected true or false, got " + Describe(node));
  }
  return value;
}

// Visits the entries of a map in file order, rejecting non-string and duplicate keys.
template <typename Visit>
void ForEachEntry(const Context& ctx, const YAML::Node& map, const std::string& prefix,
                  Visit visit) {
  std::set<std::string> seen;
  for (auto it = map.begin(); it != map.end(); ++it) {
    const YAML::Node key_node = it->first;
    const YAML::Node value = it->second;
    const std::string key_text = key_node.IsScalar() ? key_node.Scalar() : Describe(key_node);
    const std::string path = prefix.empty() ? key_text : prefix + "." + key_text;
    if (!key_node.IsScalar()) ctx.Fail(key_node, path, "keys must be strings");
    if (!seen.insert(key_text).second) ctx.Fail(key_node, path, "duplicate key");
    visit(key_text, path, value, key_node);
  }
}

bool IsValidName(const std::string& name) {
  if (name.empty()) return false;
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-' || c == '.';
    if (!ok) return false;
  }
  return true;
}

bool IsValidEnvName(const std::string& name) {
  if (name.empty() || (name[0] >= '0' && name[0] <= '9')) return false;
  for (char c : name) {
    const bool ok =
        (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
    if (!ok) return false;
  }
  return true;
}

RestartPolicy ParseRestart(const Context& ctx, const YAML::Node& node, const std::string& key) {
  if (node.IsScalar()) {
    const std::string& text = node.Scalar();
    if (text == "never") return RestartPolicy::kNever;
    if (text == "on-failure") return RestartPolicy::kOnFailure;
    if (text == "always") return RestartPolicy::kAlways;
  }
  ctx.Fail(node, key, "expected never|on-failure|always, got " + Describe(node));
}

ComponentSpec ParseComponent(const Context& ctx, const YAML::Node& node, const std::string& path) {
  if (!node.IsMap()) ctx.Fail(node, path, "expected a map, got " + Describe(node));
  ComponentSpec spec;
  spec.line = Context::LineOf(node);
  bool has_name = false;
  bool has_executable = false;
  ForEachEntry(
      ctx, node, path,
      [&](const std::string& key, const std::string& key_path, const YAML::Node& value,
          const YAML::Node& key_node) {
        if (key == "name") {
          spec.name = GetString(ctx, value, key_path);
          if (!IsValidName(spec.name)) {
            ctx.Fail(value, key_path,
                     "expected letters, digits, '_', '-' or '.', got '" + spec.name + "'");
          }
          has_name = true;
        } else if (key == "executable") {
          spec.executable = GetString(ctx, value, key_path);
          if (spec.executable.empty()) ctx.Fail(value, key_path, "must not be empty");
          has_executable = true;
        } else if (key == "args") {
          if (!value.IsSequence()) {
            ctx.Fail(value, key_path, "expected a list of strings, got " + Describe(value));
          }
          for (std::size_t i = 0; i < value.size(); ++i) {
            spec.args.push_back(GetString(ctx, value[i], key_path + "[" + std::to_string(i) + "]"));
          }
        } else if (key == "env") {
          if (!value.IsMap()) {
            ctx.Fail(value, key_path, "expected a map of NAME: value, got " + Describe(value));
          }
          ForEachEntry(ctx, value, key_path,
                       [&](const std::string& env_key, const std::string& env_path,
                           const YAML::Node& env_value, const YAML::Node& env_key_node) {
                         if (!IsValidEnvName(env_key)) {
                           ctx.Fail(env_key_node, env_path,
                                    "not a valid environment variable name");
                         }
                         if (env_key == "MQA_DOMAIN_ID") {
                           ctx.Fail(env_key_node, env_path, "set by the launcher from 'domain_id'");
                         }
                         spec.env.emplace_back(env_key, GetString(ctx, env_value, env_path));
                       });
        } else if (key == "restart") {
          spec.restart = ParseRestart(ctx, value, key_path);
        } else if (key == "max_restarts") {
          spec.max_restarts = GetInt(ctx, value, key_path);
          if (spec.max_restarts < 0) {
            ctx.Fail(value, key_path, "must be >= 0, got " + value.Scalar());
          }
        } else if (key == "required") {
          spec.required = GetBool(ctx, value, key_path);
        } else if (key == "start_delay_s") {
          spec.start_delay_s = GetNonNegativeDouble(ctx, value, key_path);
        } else {
          ctx.Fail(key_node, key_path,
                   "unknown key (expected name, executable, args, env, restart, "
                   "max_restarts, required, start_delay_s)");
        }
      });
  if (!has_name) ctx.Fail(node, path + ".name", "missing");
  if (!has_executable) ctx.Fail(node, path + ".executable", "missing");
  return spec;
}

}  // namespace

const char* RestartPolicyName(RestartPolicy policy) {
  switch (policy) {
    case RestartPolicy::kNever:
      return "never";
    case RestartPolicy::kOnFailure:
      return "on-failure";
    case RestartPolicy::kAlways:
      return "always";
  }
  return "?";
}

LaunchFile ParseLaunchText(const std::string& text, const std::string& source) {
  const Context ctx(source);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    // e.mark is 0-based; e.msg is the bare message (e.what() repeats the position).
    ctx.Fail(e.mark.is_null() ? 0 : e.mark.line + 1, "", "malformed YAML: " + e.msg);
  }
  if (!root.IsMap()) {
    ctx.Fail(root.IsNull() ? 1 : Context::LineOf(root), "",
             "expected a map with keys domain_id and components, got " + Describe(root));
  }
  LaunchFile file;
  file.source = source;
  bool has_components = false;
  ForEachEntry(ctx, root, "",
               [&](const std::string& key, const std::string& path, const YAML::Node& value,
                   const YAML::Node& key_node) {
                 if (key == "domain_id") {
                   file.domain_id = GetInt(ctx, value, path);
                   if (file.domain_id < 0 || file.domain_id > kMaxDomainId) {
                     ctx.Fail(
                         value, path,
                         "expected 0.." + std::to_string(kMaxDomainId) + ", got " + value.Scalar());
                   }
                 } else if (key == "shutdown_grace_s") {
                   file.shutdown_grace_s = GetNonNegativeDouble(ctx, value, path);
                 } else if (key == "restart_backoff_s") {
                   file.restart_backoff_s = GetNonNegativeDouble(ctx, value, path);
                 } else if (key == "dds_security_dir") {
                   file.dds_security_dir = GetString(ctx, value, path);
                   if (file.dds_security_dir.empty()) {
                     ctx.Fail(value, path, "expected a directory, got an empty string");
                   }
                 } else if (key == "components") {
                   has_components = true;
                   if (!value.IsSequence() || value.size() == 0) {
                     ctx.Fail(value, path, "expected a non-empty list, got " + Describe(value));
                   }
                   for (std::size_t i = 0; i < value.size(); ++i) {
                     const std::string item = "components[" + std::to_string(i) + "]";
                     ComponentSpec spec = ParseComponent(ctx, value[i], item);
                     for (const ComponentSpec& other : file.components) {
                       if (other.name == spec.name) {
                         ctx.Fail(value[i]["name"], item + ".name",
                                  "duplicate name '" + spec.name + "' (first at line " +
                                      std::to_string(other.line) + ")");
                       }
                     }
                     file.components.push_back(std::move(spec));
                   }
                 } else {
                   ctx.Fail(key_node, path,
                            "unknown key (expected domain_id, components, shutdown_grace_s, "
                            "restart_backoff_s, dds_security_dir)");
                 }
               });
  if (!has_components) ctx.Fail(1, "components", "missing");
  return file;
}

LaunchFile ParseLaunchFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument(path + ": cannot read launch file");
  std::ostringstream text;
  text << in.rdbuf();
  return ParseLaunchText(text.str(), path);
}

std::string FormatLaunchFile(const LaunchFile& file) {
  std::ostringstream out;
  out << "launch file: " << file.source << "\n";
  out << "domain_id: " << file.domain_id << " (MQA_DOMAIN_ID)\n";
  out << "shutdown_grace_s: " << file.shutdown_grace_s << "\n";
  out << "restart_backoff_s: " << file.restart_backoff_s << "\n";
  if (!file.dds_security_dir.empty()) {
    out << "dds_security_dir: " << file.dds_security_dir << " (MQA_DDS_SECURITY_DIR)\n";
  }
  out << "components: " << file.components.size() << "\n";
  for (const ComponentSpec& c : file.components) {
    out << "  - " << c.name << ": " << c.executable;
    for (const std::string& arg : c.args) out << " '" << arg << "'";
    out << "\n";
    out << "    restart: " << RestartPolicyName(c.restart);
    if (c.restart != RestartPolicy::kNever) out << " (max " << c.max_restarts << ")";
    out << ", required: " << (c.required ? "yes" : "no");
    out << ", start_delay_s: " << c.start_delay_s << "\n";
    for (const auto& [key, value] : c.env) out << "    env " << key << "=" << value << "\n";
  }
  return out.str();
}

}  // namespace mqa::launch
