#include "components/common/node/component_main.h"

#include <stdexcept>

namespace mqa {

ComponentArgs ParseComponentArgs(int argc, char** argv) {
  ComponentArgs args;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* flag) -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(std::string(flag) + ": missing value");
      return argv[++i];
    };
    if (a == "--config") {
      args.config_path = value("--config");
    } else if (a == "--domain-id") {
      const std::string v = value("--domain-id");
      try {
        args.domain_id = std::stoi(v);
      } catch (const std::exception&) {
        throw std::invalid_argument("--domain-id: expected an integer, got '" + v + "'");
      }
      if (args.domain_id < 0 || args.domain_id > 232) {
        throw std::invalid_argument("--domain-id: expected 0..232, got " + v);
      }
    } else if (a == "--help" || a == "-h") {
      args.help = true;
    } else {
      throw std::invalid_argument("unknown argument '" + a + "'");
    }
  }
  return args;
}

}  // namespace mqa
