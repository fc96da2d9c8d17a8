#pragma once
// `mqa eval qa --over-dds`: the episodes of a dataset through the system's components over DDS,
// instead of through its cores in one process (components/eval/qa_eval.h). For each episode
// the sim is reset to the episode's scene (its seed and difficulty), the question text goes in
// on rt/mqa/question with the push budget, and the Answer that comes back is scored the way
// the in-process evaluation scores its own. Perception and planner are the launched ones.

#include <stdexcept>
#include <string>

#include "components/eval/qa_eval.h"

namespace mqa::cli {

struct OverDdsOptions {
  std::string launch;      // start these components first; "" = a system already running
  double timeout_s = 300;  // for each reset and each answer
};

// No simulation or QA service on the domain within the timeout (exit 3).
struct NoSystemError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// options.max_steps and options.limit apply; the other options are the launched system's.
// Throws std::invalid_argument for a bad launch file or dataset, NoSystemError when nothing
// answers. An episode whose reset or answer does not come gets an error and counts as wrong.
eval::QaEvalReport RunQaEvalOverDds(const std::string& data_dir, const eval::QaEvalOptions& options,
                                    const OverDdsOptions& over_dds,
                                    const eval::Progress& progress = {});

}  // namespace mqa::cli
