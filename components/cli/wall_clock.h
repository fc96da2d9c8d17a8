#pragma once
// Wall-clock time in nanoseconds since the epoch: the clock of DDS source timestamps
// (ReceiveInfo::source_timestamp_ns), so a command can place its own moments among them.

#include <chrono>
#include <cstdint>

namespace mqa::cli {

inline int64_t WallNowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace mqa::cli
