#pragma once
#include <string>
#include <vector>

namespace mqa::cli {
// mqa bench dds [--quick] [--json] [--samples N]
// One-way latency p50/p90/p99 and delivered fraction for a 16-byte message and a
// 351 KB RGB-D sample (224x224 rgb8 + 32FC1), at 30 Hz and flat out, over shared
// memory and UDP (loopback), between two processes; a same-size memcpy measured
// in the same run is the reference.
int RunBenchDdsCommand(const std::vector<std::string>& args);
}  // namespace mqa::cli
