#pragma once
// `mqa bench planner [--model MODEL] [--steps N] [--json]`: median time of one planning step of
// the learned planner (inference only: the new frame's CNN, the sequence encoder over the
// episode so far and the heads; perception and the frame's resizing are timed apart) at 1 and
// 2 torch threads. Without --model it uses deploy/models/planner_gru.pt, else fresh weights.

#include <string>
#include <vector>

namespace mqa::cli {

int RunBenchPlannerCommand(const std::vector<std::string>& args);

}  // namespace mqa::cli
