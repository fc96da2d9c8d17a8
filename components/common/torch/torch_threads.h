#pragma once
// The process-wide settings every binary that runs a libtorch model makes before the
// first model runs: the perception segmenter and the planner's sequence learner alike.
// No torch type appears here, so that callers need not include torch.

namespace mqa {

// Sets torch's intra-op thread count (the results of a model can change with it, since
// float sums are split differently).
// Once per process it also
//   - gives the inter-op pool one thread (it can be sized only before first use), and
//   - keeps large buffers on the heap (glibc mallopt: mmap threshold 256 MiB, trim
//     threshold 512 MiB), so that a frame or a batch reuses the pages of the last one.
//     With glibc's defaults every tensor buffer over the (dynamic) mmap threshold was
//     mapped afresh and page-faulted, which made the segmenter 2.4x slower in inference
//     and 3.4x in training than its arithmetic (README, "Benchmarks").
// Throws std::invalid_argument when threads < 1.
void SetTorchThreads(int threads);

}  // namespace mqa
