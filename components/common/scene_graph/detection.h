#pragma once
// What perception says about one frame, as the core types see it (the wire
// type mqa::msg::Detections stops at the nodes). Pure data.

#include <cstdint>
#include <string>
#include <vector>

#include "components/common/scene_graph/scene_graph.h"

namespace mqa::graph {

// A binary mask over a width x height image, row-major, 1 = inside.
struct Mask {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> data;  // width * height values, 0 or 1
  int Area() const;
  bool At(int u, int v) const { return data[static_cast<size_t>(v) * width + u] != 0; }
};

struct Detection {
  int id = 0;  // detector's id within the frame (ground-truth backend: the sim's id)
  std::string category;
  double score = 1;
  BoxPx bbox;                   // of the mask
  double visible_fraction = 1;  // estimated share of the object not covered
  Mask mask;                    // visible pixels
  Vec3 p_W;                     // metres: the mask's centroid back-projected by depth
};

// Metres along the optical axis per pixel (32FC1), row-major; NaN where nothing was hit.
struct DepthMap {
  int width = 0;
  int height = 0;
  std::vector<float> data;
  float At(int u, int v) const { return data[static_cast<size_t>(v) * width + u]; }
};

// One settled frame's detections, tied to its episode and step.
struct FrameDetections {
  std::string episode_id;
  int step = 0;
  int width = 0;
  int height = 0;
  std::vector<Detection> detections;
};

}  // namespace mqa::graph
