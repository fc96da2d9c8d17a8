#pragma once
// Benchmarks of the robot side (not tests: wall times on this machine), for `mqa bench sim`.
//
//   PlannerBench p = BenchPlanner(200);            // IK solve, 81-point path, push plan
//   PushStepBench s = BenchPushStep(8, sim::Difficulty::kHard);
//
// The push step is what one MQA action costs in the simulation: render depth, plan (IK),
// drive the tool through the objects (physics), re-settle, and render the new frame
// (RGB + depth + ids). Seeds 0..N-1; the cell and direction of each seed come from
// mqa::Rng(seed), over the inner 20 x 20 cells.

#include <string>
#include <vector>

#include "simulation/scene/scene_generator.h"

namespace mqa::robot {

struct TimingStats {
  int count = 0;
  double median_s = 0.0;
  double p90_s = 0.0;
  double max_s = 0.0;
};
TimingStats Summarize(std::vector<double> samples_s);

struct PlannerBench {
  TimingStats ik_solve;    // one tool-down IK from the home configuration
  TimingStats ik_path_81;  // 81-point warm-started straight push line
  TimingStats push_plan;   // PushPlanner::Plan on a flat-floor depth image
};
PlannerBench BenchPlanner(int samples);

struct PushStepBench {
  TimingStats step;                     // whole step, as below
  TimingStats plan;                     // depth render + plan
  TimingStats execute;                  // ExecuteToolPath: tool motion + re-settle
  TimingStats render;                   // the after frame (RGB, depth, ids)
  int accepted = 0;                     // pushes accepted (the rest were rejected, still timed)
  double mean_moved = 0;                // objects moved per accepted push
  std::vector<std::string> rejections;  // "seed N: reason"
};
PushStepBench BenchPushStep(int seeds, sim::Difficulty difficulty);

// Human-readable lines (one per figure) for the bench command.
std::string FormatPlannerBench(const PlannerBench& b);
std::string FormatPushStepBench(const PushStepBench& b, const std::string& label);

}  // namespace mqa::robot
