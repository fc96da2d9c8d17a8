#pragma once
// The whole of a component's main():
//
//   int main(int argc, char** argv) {
//     return mqa::RunComponentMain<SimNode>(argc, argv, "sim", &SimNodeOptions::Load);
//   }
//
// Parses `--config FILE` and `--domain-id N`, loads the options (a bad key is
// named and the exit code is 2), builds the node, runs until SIGINT/SIGTERM,
// then destroys the node (deleting its participant so peers unmatch at once)
// and returns 0; a failure while building or running returns 1.

#include <unistd.h>
#include <cstdio>
#include <exception>
#include <functional>
#include <string>

#include "components/common/config/config.h"
#include "components/common/log/log.h"
#include "components/common/node/signals.h"

namespace mqa {

struct ComponentArgs {
  std::string config_path;  // "" when none was given
  int domain_id = -1;       // -1: from the config or MQA_DOMAIN_ID
  bool help = false;
  std::string help_text;  // with help: the usage to print
};

// CLI11. Throws std::invalid_argument naming the bad argument (an unknown one, a missing value,
// a domain outside 0..232).
ComponentArgs ParseComponentArgs(int argc, char** argv);

template <class NodeT, class OptionsT>
int RunComponentMain(int argc, char** argv, const char* name,
                     OptionsT (*load)(ConfigReader& config, const ComponentArgs& args)) {
  BlockTerminationSignals();  // before DDS starts its threads
  SetLogComponent(name);
  OptionsT options;
  try {
    const ComponentArgs args = ParseComponentArgs(argc, argv);
    if (args.help) {
      std::fputs(args.help_text.c_str(), stdout);
      return 0;
    }
    ConfigReader config = args.config_path.empty() ? ConfigReader::Parse("{}", "(defaults)")
                                                   : ConfigReader::LoadFile(args.config_path);
    options = load(config, args);
    config.Finish();
  } catch (const std::exception& e) {
    Log().error("configuration error: {}", e.what());
    return 2;
  }
  try {
    NodeT node(std::move(options));
    Log().info("running (pid {}); SIGINT or SIGTERM stops", static_cast<int>(getpid()));
    const int signal_number = WaitForTerminationSignal();
    Log().info("signal {}, stopping", signal_number);
  } catch (const std::exception& e) {
    Log().error("error: {}", e.what());
    return 1;
  }
  return 0;
}

}  // namespace mqa
