#pragma once
// `mqa bench sim [--seeds N] [--json] [--quick]`: settle-time figures of the simulation.
// Prints median and p90 over N (>= 8, default 8; --quick: 8) seeds of: settling an easy
// and a hard scene, and re-settling a hard scene after one object was displaced. --json
// prints the same figures as one JSON object. Not a test: wall times on this machine.

#include <string>
#include <vector>

namespace mqa::cli {

// args: what follows `mqa bench sim`. Returns the exit code; throws nothing.
int RunBenchSimCommand(const std::vector<std::string>& args);

}  // namespace mqa::cli
