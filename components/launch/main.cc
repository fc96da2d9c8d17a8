// mqa-launch: standalone `mqa launch` (same as `mqa launch ARGS...`).
#include <string>
#include <vector>

#include "components/launch/launch_command.h"

int main(int argc, char** argv) {
  return mqa::cli::RunLaunchCommand(std::vector<std::string>(argv + 1, argv + argc));
}
