#pragma once
// Run-length encoding of binary masks, as on the wire (Detection.mask_runs):
// the mask read row-major, as run lengths alternating 0s and 1s, starting with
// a run of 0s (which may be 0 long); the runs sum to width * height. A full
// 224 x 224 mask of one blob costs a few hundred bytes instead of 50 KB.

#include <cstdint>
#include <vector>

#include "components/common/scene_graph/detection.h"

namespace mqa::graph {

std::vector<uint32_t> EncodeRle(const Mask& mask);
// Throws std::invalid_argument when the runs do not sum to width * height or
// the size is not positive.
Mask DecodeRle(const std::vector<uint32_t>& runs, int width, int height);

}  // namespace mqa::graph
