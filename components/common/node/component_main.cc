#include "components/common/node/component_main.h"

#include <CLI/CLI.hpp>
#include <filesystem>
#include <stdexcept>
#include <vector>

namespace mqa {

ComponentArgs ParseComponentArgs(int argc, char** argv) {
  ComponentArgs args;
  const std::string name =
      argc > 0 ? std::filesystem::path(argv[0]).filename().string() : "mqa-component";
  CLI::App app{name + ": an mqa component (runs until SIGINT or SIGTERM)", name};
  app.add_option("--config", args.config_path, "the component's YAML configuration");
  app.add_option("--domain-id", args.domain_id, "DDS domain (else the config or MQA_DOMAIN_ID)")
      ->check(CLI::Range(0, 232));
  std::vector<std::string> reversed;  // CLI11 pops from the back
  for (int i = argc - 1; i >= 1; --i) reversed.emplace_back(argv[i]);
  try {
    app.parse(reversed);
  } catch (const CLI::CallForHelp&) {
    args.help = true;
    args.help_text = app.help();
  } catch (const CLI::ParseError& e) {
    throw std::invalid_argument(e.what());
  }
  return args;
}

}  // namespace mqa
