// mqa-snapshot: the `mqa sim snapshot` command as its own binary.
#include <string>
#include <vector>

#include "simulation/render/snapshot_command.h"

int main(int argc, char** argv) {
  return mqa::cli::RunSnapshotCommand(std::vector<std::string>(argv + 1, argv + argc));
}
