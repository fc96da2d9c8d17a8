#pragma once
// The relations of a scene graph and of the simulator's 3-D truth: one type and one spelling
// ("above", "below", "nearby") for the graph, the ground truth, the datasets and the CLI.
// The wire (idl/mqa/msg/SceneGraph.idl RELATION_*) uses the same numbers.

#include <string_view>

namespace mqa::graph {

enum class Relation { kAbove = 0, kBelow = 1, kNearby = 2 };

inline constexpr Relation kAllRelations[] = {Relation::kAbove, Relation::kBelow, Relation::kNearby};

// "above", "below", "nearby"; ParseRelation throws std::invalid_argument naming the value.
std::string_view RelationName(Relation relation);
Relation ParseRelation(std::string_view name);

}  // namespace mqa::graph
