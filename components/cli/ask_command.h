#pragma once
#include <string>
#include <vector>

namespace mqa::cli {
// mqa ask "TEXT" [--timeout S] [--episode ID] [--max-steps N] [--json]
// Publishes a Question and waits for the Answer with the same question id.
// Exit 0 with an OK answer, 1 with an ERROR answer, 2 on bad arguments,
// 3 when no answer came in time.
int RunAskCommand(const std::vector<std::string>& args);
}  // namespace mqa::cli
