#include "components/common/scene_graph/relation.h"

#include <stdexcept>
#include <string>

namespace mqa::graph {

std::string_view RelationName(Relation relation) {
  switch (relation) {
    case Relation::kAbove:
      return "above";
    case Relation::kBelow:
      return "below";
    case Relation::kNearby:
      return "nearby";
  }
  return "nearby";
}

Relation ParseRelation(std::string_view name) {
  if (name == "above") return Relation::kAbove;
  if (name == "below") return Relation::kBelow;
  if (name == "nearby") return Relation::kNearby;
  throw std::invalid_argument("relation: expected above|below|nearby, got '" + std::string(name) +
                              "'");
}

}  // namespace mqa::graph
