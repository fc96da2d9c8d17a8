// mqa-bench-sim: standalone `mqa bench sim` until the mqa CLI links mqa_bench_sim_command.
#include <string>
#include <vector>

#include "simulation/world/bench_sim_command.h"

int main(int argc, char** argv) {
  return mqa::cli::RunBenchSimCommand(std::vector<std::string>(argv + 1, argv + argc));
}
