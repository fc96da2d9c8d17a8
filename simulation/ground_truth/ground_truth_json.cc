#include "simulation/ground_truth/ground_truth_json.h"

#include "simulation/ground_truth/ground_truth_calculator.h"

namespace mqa::sim {

nlohmann::json PoseToJson(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  const Eigen::Vector3d p = X.translation();
  return {{"p", {p.x(), p.y(), p.z()}}, {"q", {q.w(), q.x(), q.y(), q.z()}}};
}

nlohmann::json FrameTruthToJson(const FrameTruth& truth) {
  nlohmann::json objects = nlohmann::json::array();
  for (const ObjectTruth& o : truth.objects) {
    objects.push_back({{"id", o.id},
                       {"category", o.category},
                       {"X_WO", PoseToJson(o.X_WO)},
                       {"visible_pixels", o.visible_pixels},
                       {"alone_pixels", o.alone_pixels},
                       {"visible_fraction", o.visible_fraction},
                       {"bbox", {o.bbox_x, o.bbox_y, o.bbox_w, o.bbox_h}},
                       {"occluders", o.occluders},
                       {"occluder_pixels", o.occluder_pixels}});
  }
  nlohmann::json relations = nlohmann::json::array();
  for (const RelationTruth& r : truth.relations) {
    relations.push_back({{"src", r.src}, {"dst", r.dst}, {"relation", RelationName(r.relation)}});
  }
  return {{"objects", objects}, {"relations", relations}};
}

}  // namespace mqa::sim
