#pragma once
// INTERNAL to components/perception/learned (includes torch): reading and
// writing segmenter model files.

#include <string>
#include <vector>

#include "components/perception/learned/segmenter.h"
#include "components/perception/learned/segmenter_input.h"
#include "components/perception/learned/segmenter_net.h"

namespace mqa::perception {

// 2: the semantic head at full resolution (segmenter_net.h); 3: that head residual over
// logits at 1/2; 4: the instance maps at full resolution too (stride 1). Versions 2 to 4
// are read; version-1 files are refused. Training writes version 3 unless told 4.
inline constexpr int kSegmenterModelVersion = 4;
inline constexpr int kOldestSegmenterModelVersion = 2;

void SaveSegmenterModel(net::SegmenterNet& model, const SegmenterInfo& info,
                        const std::string& path);
// Throws std::runtime_error naming the file.
net::SegmenterNet LoadSegmenterModel(const std::string& path, SegmenterInfo* info);

// The encoded frame and its working space, reused between frames (no allocation once grown).
struct SegmenterInputBuffer {
  std::vector<float> values;  // channels x H x W (segmenter_input.h)
  SegmenterInputScratch scratch;
};

// One frame through `model` (in eval mode, no gradient) into `maps`; `input` is
// reused between calls (the encoded frame and its working space), and the frame takes the layout of
// the model's weights (channels-last in a loaded Segmenter, torch's default in training). With
// `symmetries` > 1 the frame goes through in that many views, one batch: test-time augmentation
// over the symmetries of the square bin (SegmenterInfo::symmetries), at about that many times the
// network's time. Each view's maps are mapped back to the frame (semantic probabilities, centres,
// visible fractions, and the offset vectors turned and mirrored back) and the maps are their mean.
// With `keep_probabilities` maps.semantic_prob receives every class's probability (for
// ApplySemanticBias); otherwise it is left empty.
struct SegmenterRunOptions {
  int symmetries = 1;  // 1, 2, 4 or 8 (IsSegmenterSymmetryCount); 8 needs a square frame
  bool keep_probabilities = false;
};
void RunSegmenterNet(net::SegmenterNet& model, const SegmenterInfo& info, const uint8_t* rgb,
                     const float* depth, SegmenterInputBuffer& input, SegmenterMaps& maps,
                     const SegmenterRunOptions& options = {});

}  // namespace mqa::perception
