#pragma once
// The log of an mqa process (spdlog), one format everywhere, every line on stderr:
//
//   [2025-12-15 15:40:01.123] [sim-node] [info] running (pid 4242); SIGINT or SIGTERM stops
//
// local time to the millisecond, the component's name, the level, the message. A component
// names itself once at start-up (RunComponentMain does); until then, and in the `mqa` CLI, the
// name is "mqa". What a command prints for its user (results) goes to stdout, never here.
// MQA_LOG_LEVEL=trace|debug|info|warn|error|critical|off sets the level (default info).
//
//   mqa::Log().warn("push {} refused: {}", action_id, reason);   // fmt syntax
//
// Thread safe: the logger is created once and never replaced (SetLogComponent changes only
// its pattern).

#include <spdlog/logger.h>
#include <string>
#include <string_view>

namespace mqa {

spdlog::logger& Log();

// Names the component in every later line ("sim-node", "planner-node", ...).
void SetLogComponent(std::string_view component);

// The spdlog pattern of a component's lines.
std::string LogPattern(std::string_view component);

}  // namespace mqa
