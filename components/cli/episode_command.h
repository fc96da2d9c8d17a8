#pragma once
#include <string>
#include <vector>

namespace mqa::cli {
// mqa reset [--seed N] [--difficulty easy|hard] [--episode ID] [--timeout S]
// Publishes EpisodeControl RESET and waits for the sim's SETTLED (or ERROR) status.
// Exit 0 settled, 1 the sim answered ERROR, 2 bad usage, 3 no sim or no status in time.
int RunResetCommand(const std::vector<std::string>& args);
// mqa push GX GY DIR | --stop  [--episode ID] [--step N] [--timeout S]
// GX, GY in 0..27 (the push grid), DIR in 0..7; anything else (or an extra argument) is a
// usage error. Publishes a PushAction and waits for its ActionResult. Exit 0 accepted,
// 1 rejected by the driver, 2 bad usage, 3 no driver or no result in time.
int RunDdsPushCommand(const std::vector<std::string>& args);
}  // namespace mqa::cli
