#pragma once
// Detections drawn over the RGB frame (OpenCV): each mask tinted in a colour of
// its own with its outline, its box, and "id category score" at the box corner.

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "components/common/scene_graph/detection.h"

namespace mqa::perception {

// rgb: CV_8UC3 in R G B order. Returns a BGR picture (for cv::imwrite), scaled by
// `scale` (nearest) so small frames stay legible.
cv::Mat DrawDetections(const cv::Mat& rgb, const std::vector<graph::Detection>& detections,
                       int scale = 2);

}  // namespace mqa::perception
