// mqa-dataset: standalone `mqa dataset ...` until components/cli links it.
#include <string>
#include <vector>

#include "simulation/dataset/dataset_command.h"

int main(int argc, char** argv) {
  return mqa::cli::RunDatasetCommand(std::vector<std::string>(argv + 1, argv + argc));
}
