#include "components/common/torch/torch_threads.h"

#include <ATen/Parallel.h>
#include <c10/util/Exception.h>
#include <malloc.h>

#include <mutex>
#include <stdexcept>
#include <string>

namespace mqa {

void SetTorchThreads(int threads) {
  if (threads < 1) {
    throw std::invalid_argument("threads: must be at least 1 (got " + std::to_string(threads) +
                                ")");
  }
  // Once per process: the allocator keeps freed tensor buffers for the next frame, and
  // the inter-op pool gets one thread.
  static std::once_flag once;
  std::call_once(once, [] {
    mallopt(M_MMAP_THRESHOLD, 256 << 20);
    mallopt(M_TRIM_THRESHOLD, 512 << 20);
    try {
      at::set_num_interop_threads(1);
    } catch (const c10::Error&) {
      // already started by a model that ran before: leave it
    }
  });
  at::set_num_threads(threads);
}

}  // namespace mqa
