#pragma once
// The graph store's relations as deploy/graph_store.yaml ships them (`relations`,
// `relation_threshold`): the defaults of `mqa eval qa|graph|all` and of `mqa bench graph
// --data`, so that they measure the shipped graph. The threshold was chosen on the QA
// validation splits with the shipped detector (deploy/models/relations.md, "Closed loop"); the
// forest file's own 0.36 was chosen on frame pairs of both perception backends pooled.
// tests/cli_test.sh checks that this and the YAML agree.

#include <string>

#include "components/common/config/deploy_path.h"

namespace mqa::cli {

inline constexpr const char* kShippedRelations = "learned";
inline constexpr double kShippedRelationThreshold = 0.25;

// The relation forest: `given`, or the shipped deploy/models/relations.forest.
inline std::string RelationModel(const std::string& given) {
  return given.empty() ? DeployPath("models/relations.forest") : given;
}

}  // namespace mqa::cli
