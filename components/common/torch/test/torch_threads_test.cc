#include "components/common/torch/torch_threads.h"

#include <ATen/Parallel.h>
#include <gtest/gtest.h>
#include <malloc.h>

#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace mqa {
namespace {

// The buffer escapes through here, so that the compiler cannot elide the allocation.
void* volatile escaped = nullptr;

TEST(TorchThreadsTest, SetsTheIntraOpThreadCount) {
  SetTorchThreads(2);
  EXPECT_EQ(at::get_num_threads(), 2);
  SetTorchThreads(1);
  EXPECT_EQ(at::get_num_threads(), 1);
}

TEST(TorchThreadsTest, RefusesFewerThanOneThread) {
  EXPECT_THROW(SetTorchThreads(0), std::invalid_argument);
  EXPECT_THROW(SetTorchThreads(-3), std::invalid_argument);
}

// 48 MiB is above the largest threshold glibc's dynamic rule ever sets (32 MiB), so
// with its defaults such a buffer is always a fresh mapping, page-faulted on first touch
// and unmapped on free; after SetTorchThreads it comes from the heap and stays there.
TEST(TorchThreadsTest, LargeBuffersComeFromTheHeapAndStayThere) {
  SetTorchThreads(1);
  const size_t bytes = size_t{48} << 20;
  const size_t mapped_before = mallinfo2().hblks;
  void* buffer = std::malloc(bytes);
  ASSERT_NE(buffer, nullptr);
  escaped = buffer;
  std::memset(buffer, 1, bytes);
  EXPECT_EQ(mallinfo2().hblks, mapped_before);
  std::free(buffer);
  EXPECT_GE(mallinfo2().arena, bytes);  // not trimmed back to the system
}

}  // namespace
}  // namespace mqa
