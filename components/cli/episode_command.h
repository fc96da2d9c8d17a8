#pragma once
#include <string>
#include <vector>

namespace mqa::cli {
// mqa reset [--seed N] [--difficulty easy|hard] [--episode ID] [--timeout S]
// Publishes EpisodeControl RESET and waits for the sim's SETTLED (or ERROR) status.
int RunResetCommand(const std::vector<std::string>& args);
// mqa push GX GY DIR [--stop] [--episode ID] [--step N] [--timeout S]
// Publishes a PushAction and waits for its ActionResult. Exit 0 accepted, 1 rejected.
int RunDdsPushCommand(const std::vector<std::string>& args);
}  // namespace mqa::cli
