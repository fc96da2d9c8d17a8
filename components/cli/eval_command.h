#pragma once
// `mqa eval qa --data DIR [--max-steps N] [--perception P] [--planner P]
//   [--alignment paper|tracked] [--limit N] [--json FILE] [--quiet]`:
// the in-process closed-loop QA evaluation (components/eval/qa_eval.h). Prints the
// per-type table; --json writes every episode and score. Exit 0 on success, 2 on bad
// usage or an unreadable dataset.
// `mqa eval qa --data DIR --over-dds [--launch FILE] [--timeout S] [--max-steps N] ...`:
// the same episodes through the components over DDS (qa_eval_over_dds.h); exit 3 when no
// simulation or QA service answers.
// `mqa eval graph --data DIR [--data DIR2] [--perception ground-truth]
//   [--relations paper|mask] [--alignment paper|tracked] [--limit N] [--json FILE] [--quiet]`:
// the dynamic scene graph replayed over the datasets' frames and actions, scored against their
// truth (components/eval/graph_eval.h); one table row per directory.

#include <string>
#include <vector>

namespace mqa::cli {

int RunEvalCommand(const std::vector<std::string>& args);

}  // namespace mqa::cli
