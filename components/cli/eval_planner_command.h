#pragma once
// `mqa eval planner --data TEST_DIR[,DIR...] --model MODEL [--json] [--threads T]`:
// the learned planner's teacher-forced imitation errors (dis_e, a_e), stop accuracy.
// `mqa eval planner --ablation --easy TEST_EASY --hard TEST_HARD --models DIR [--json]`:
// Table III, DIR/planner_{transformer,rnn,lstm,gru}.pt against the paper's figures.
// Exit 0 on success, 2 on bad usage, an unreadable dataset or model.

#include <string>
#include <vector>

namespace mqa::cli {

// args: what follows `eval planner`.
int RunEvalPlannerCommand(const std::vector<std::string>& args);

}  // namespace mqa::cli
