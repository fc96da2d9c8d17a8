// mqa-bench-push [SEEDS]: the robot figures of `mqa bench sim` (IK, push plan, push step).
#include <cstdio>
#include <cstdlib>

#include "simulation/robot/push_bench.h"

int main(int argc, char** argv) {
  const int seeds = argc > 1 ? std::max(1, std::atoi(argv[1])) : 8;
  std::fputs(mqa::robot::FormatPlannerBench(mqa::robot::BenchPlanner(200)).c_str(), stdout);
  for (auto d : {mqa::sim::Difficulty::kEasy, mqa::sim::Difficulty::kHard}) {
    const auto b = mqa::robot::BenchPushStep(seeds, d);
    std::fputs(mqa::robot::FormatPushStepBench(b, mqa::sim::DifficultyName(d)).c_str(), stdout);
  }
  return 0;
}
