#pragma once
// A picture of a scene graph drawn over its RGB frame (OpenCV): each node's box in a colour of
// its own with an "id: category" label, above -> below edges as arrows from the upper object's
// box centre to the lower one's, nearby edges as thin grey lines, and optionally the push that
// followed the frame. Edge styles: observed now solid red; observed earlier dashed orange;
// inferred dashed magenta. Nodes not visible now are drawn dashed, labelled "(hidden)".
// A legend and the episode / step are written in the bottom-left and top-left margins.
//
// The frame is upscaled by `scale` (nearest neighbour) so the labels are readable; the picture
// is (height * scale) x (width * scale), BGR (cv::imwrite order).

#include <opencv2/core.hpp>
#include <optional>

#include "components/common/scene_graph/scene_graph.h"

namespace mqa::graph {

// A push of the grid (CONTRIBUTING.md): cell (grid_x, grid_y) is pixel (8 gx + 4, 8 gy + 4);
// direction d points along (cos 45d, sin 45d) in image (u, v); length_px at the bin floor.
struct PicturePush {
  int grid_x = 0;     // 0..27
  int grid_y = 0;     // 0..27
  int direction = 0;  // 0..7
  double length_px = 56;
};

struct PictureOptions {
  int width = 224;  // of the blank canvas when no frame is given (image pixels)
  int height = 224;
  int scale = 3;            // output pixels per image pixel, 1..8
  bool show_hidden = true;  // draw nodes not visible now (dashed)
  std::optional<PicturePush> push;
};

// Background of the blank canvas (BGR).
inline const cv::Scalar kPictureBackground(245, 245, 245);

// A node's colour (BGR), fixed per id.
cv::Scalar NodeColour(int id);

// `bgr`: the frame, CV_8UC3 in OpenCV's BGR order (cv::imread), or empty for a blank canvas of
// options.width x options.height. Throws std::invalid_argument naming the field for a frame of
// another type, a scale outside 1..8, an empty canvas size, or a push outside the grid.
cv::Mat DrawGraphPicture(const SceneGraph& graph, const cv::Mat& bgr,
                         const PictureOptions& options = {});

}  // namespace mqa::graph
