// mqa-sim-push: the `mqa sim push` subcommand as its own binary.
#include <string>
#include <vector>

#include "simulation/robot/push_command.h"

int main(int argc, char** argv) {
  return mqa::cli::RunPushCommand(std::vector<std::string>(argv + 1, argv + argc));
}
