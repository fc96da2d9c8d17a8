#pragma once
// MQA_DEMAND(condition): aborts with file, line and the condition text when a
// broken invariant is found (a bug in mqa, not bad user input). Active in every
// build type. Bad user input throws instead (std::invalid_argument with a message
// naming the field).

#include <cstdio>
#include <cstdlib>

namespace mqa::internal {
[[noreturn]] inline void DemandFailed(const char* condition, const char* file, int line) {
  std::fprintf(stderr, "mqa: invariant violated: %s at %s:%d\n", condition, file, line);
  std::abort();
}
}  // namespace mqa::internal

#define MQA_DEMAND(condition)                                                        \
  do {                                                                               \
    if (!(condition)) ::mqa::internal::DemandFailed(#condition, __FILE__, __LINE__); \
  } while (false)
