#pragma once
// Matching predicted instance masks to the truth's instance-id image (pure C++):
// every (detection, truth object) pair with mask IoU >= min_iou is a candidate,
// taken greedily by descending IoU, one-to-one (with min_iou >= 0.5 a pair is
// unique anyway). Used by training's validation and by `mqa eval perception`.

#include <cstdint>
#include <vector>

#include "components/common/scene_graph/detection.h"

namespace mqa::perception {

struct InstanceMatch {
  std::vector<int> truth_of_detection;   // index into truth_ids, -1 = unmatched
  std::vector<int> detection_of_truth;   // index into masks, -1 = unmatched
  std::vector<double> iou_of_detection;  // IoU with its match (0 when unmatched)
  std::vector<int> truth_area;           // visible pixels of each truth object
};

// ids: width * height instance ids (0 = background), the masks' size.
// Throws std::invalid_argument when a mask's size differs from (width, height).
InstanceMatch MatchInstances(const std::vector<const graph::Mask*>& masks, const uint16_t* ids,
                             int width, int height, const std::vector<int>& truth_ids,
                             double min_iou = 0.5);

}  // namespace mqa::perception
