#pragma once
#include <string>
#include <vector>

namespace mqa::cli {
// mqa parse "TEXT" [--json] [--vocabulary FILE] [--catalogue FILE]
// Prints the question program the QA service would run for TEXT (no DDS).
// Exit 0 when it parses, 1 with the parse error (what is wrong and what is
// supported), 2 on bad arguments.
int RunParseCommand(const std::vector<std::string>& args);
}  // namespace mqa::cli
