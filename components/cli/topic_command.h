#pragma once
#include <string>
#include <vector>

namespace mqa::cli {
// mqa topic list [--wait S] | echo TOPIC [--count N] [--timeout S] | hz TOPIC [--duration S]
int RunTopicCommand(const std::vector<std::string>& args);
}  // namespace mqa::cli
