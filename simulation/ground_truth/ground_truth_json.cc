#include "simulation/ground_truth/ground_truth_json.h"

#include <stdexcept>
#include <string>
#include <vector>

#include "components/common/geometry/pose_json.h"

namespace mqa::sim {

using nlohmann::json;

json FrameTruthToJson(const FrameTruth& truth) {
  json objects = json::array();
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
  json relations = json::array();
  for (const RelationTruth& r : truth.relations) {
    relations.push_back({r.src, r.dst, graph::RelationName(r.relation)});
  }
  return {{"objects", objects}, {"relations", relations}};
}

namespace {

// Format version 1 and 2 datasets: "p_WO": [x, y, z], "q_WO": [w, x, y, z] beside the fields.
Eigen::Isometry3d LegacyPose(const json& o) {
  const auto p = o.at("p_WO").get<std::vector<double>>();
  const auto q = o.at("q_WO").get<std::vector<double>>();
  if (p.size() != 3 || q.size() != 4) throw std::runtime_error("bad pose of object");
  return Eigen::Translation3d(p[0], p[1], p[2]) * Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
}

}  // namespace

FrameTruth FrameTruthFromJson(const json& j) {
  FrameTruth t;
  try {
    for (const json& o : j.at("objects")) {
      ObjectTruth x;
      x.id = o.at("id").get<int>();
      x.category = o.at("category").get<std::string>();
      x.X_WO = o.contains("X_WO") ? PoseFromJson(o.at("X_WO"), "object " + std::to_string(x.id))
                                  : LegacyPose(o);
      x.visible_pixels = o.at("visible_pixels").get<int>();
      x.alone_pixels = o.at("alone_pixels").get<int>();
      x.visible_fraction = o.at("visible_fraction").get<double>();
      const auto b = o.at("bbox").get<std::vector<int>>();
      if (b.size() != 4) throw std::runtime_error("bad bbox");
      x.bbox_x = b[0], x.bbox_y = b[1], x.bbox_w = b[2], x.bbox_h = b[3];
      x.occluders = o.at("occluders").get<std::vector<int>>();
      if (o.contains("occluder_pixels")) {
        x.occluder_pixels = o.at("occluder_pixels").get<std::vector<int>>();
      }
      t.objects.push_back(std::move(x));
    }
    for (const json& r : j.at("relations")) {
      t.relations.push_back({r.at(0).get<int>(), r.at(1).get<int>(),
                             graph::ParseRelation(r.at(2).get<std::string>())});
    }
  } catch (const json::exception& e) {
    throw std::runtime_error(std::string("frame truth: ") + e.what());
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(std::string("frame truth: ") + e.what());
  }
  return t;
}

}  // namespace mqa::sim
