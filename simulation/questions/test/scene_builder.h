#pragma once
// Hand-built ground truth for tests (header only).

#include <string>
#include <vector>

#include "simulation/ground_truth/ground_truth.h"

namespace mqa::questions::testing {

class SceneBuilder {
 public:
  // Adds an object; returns its id (1, 2, ...).
  int Add(const std::string& category, double visible_fraction = 1.0,
          std::vector<int> occluders = {}) {
    sim::ObjectTruth o;
    o.id = static_cast<int>(truth_.objects.size()) + 1;
    o.category = category;
    o.alone_pixels = 100;
    o.visible_pixels = static_cast<int>(visible_fraction * 100);
    o.visible_fraction = visible_fraction;
    o.occluders = std::move(occluders);
    truth_.objects.push_back(o);
    return o.id;
  }
  // `upper` lies on `lower` (both relations, as the ground truth lists them).
  SceneBuilder& Stack(int upper, int lower) {
    truth_.relations.push_back({upper, lower, sim::Relation::kAbove});
    truth_.relations.push_back({lower, upper, sim::Relation::kBelow});
    return *this;
  }
  SceneBuilder& Near(int a, int b) {
    truth_.relations.push_back({a, b, sim::Relation::kNearby});
    truth_.relations.push_back({b, a, sim::Relation::kNearby});
    return *this;
  }
  // Places the object's centre (m); objects start at the origin.
  SceneBuilder& At(int id, double x_m, double y_m) {
    object(id).X_WO.translation() = Eigen::Vector3d(x_m, y_m, 0.0);
    return *this;
  }
  // Removes every relation that involves `id` (it was pushed out of its stack).
  SceneBuilder& Unstack(int id) {
    std::erase_if(truth_.relations, [&](const sim::RelationTruth& r) {
      return r.relation != sim::Relation::kNearby && (r.src == id || r.dst == id);
    });
    return *this;
  }
  sim::ObjectTruth& object(int id) { return truth_.objects[static_cast<size_t>(id - 1)]; }
  const sim::FrameTruth& truth() const { return truth_; }

 private:
  sim::FrameTruth truth_;
};

}  // namespace mqa::questions::testing
