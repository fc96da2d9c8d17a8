#pragma once
// Ground truth of one frame: what is where, what is seen, what is on what.
// Computed by simulation/ground_truth from the poses and the rendered instance
// ids; consumed by the question generator, the oracle, the dataset tool and
// evaluation. Pure data.

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "components/common/scene_graph/relation.h"

namespace mqa::sim {

struct ObjectTruth {
  int id = 0;  // value in the instance-id image
  std::string category;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();  // metres
  int visible_pixels = 0;  // pixels of this object in the full render
  int alone_pixels = 0;    // pixels when rendered alone from the same view
  // visible_pixels / alone_pixels; 0 when alone_pixels is 0 (outside the view).
  double visible_fraction = 0.0;
  // Visible-pixel bounding box in the image (px, x right, y down); empty when not visible.
  int bbox_x = 0, bbox_y = 0, bbox_w = 0, bbox_h = 0;
  // Ids of the objects covering pixels this object would show when alone,
  // ascending. The bin (id 0) is never listed, though its walls can hide pixels.
  std::vector<int> occluders;
  // occluder_pixels[i]: how many of this object's alone pixels occluders[i] covers.
  std::vector<int> occluder_pixels;
};

using graph::Relation;  // components/common/scene_graph/relation.h

// src `relation` dst, true in 3-D (not image heuristics). Above/below come in
// pairs (a above b and b below a); nearby is listed both ways.
struct RelationTruth {
  int src = 0;
  int dst = 0;
  Relation relation = Relation::kNearby;
};

struct FrameTruth {
  std::vector<ObjectTruth> objects;  // sorted by id
  std::vector<RelationTruth> relations;

  // nullptr when absent.
  const ObjectTruth* FindObject(int id) const;
};

}  // namespace mqa::sim
