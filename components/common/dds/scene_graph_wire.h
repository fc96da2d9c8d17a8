#pragma once
// Wire <-> core conversion of the scene graph and of detections, shared by every
// node that sends or reads them (graph store, planner, QA service, perception, CLI).
// The wire relation/source octets are tied to the core enums by static_asserts.

#include "components/common/scene_graph/detection.h"
#include "components/common/scene_graph/scene_graph.h"
#include "mqa/msg/Detections.h"
#include "mqa/msg/SceneGraph.h"

namespace mqa::dds {

graph::SceneGraph FromWire(const mqa::msg::SceneGraph& wire);
mqa::msg::SceneGraph ToWire(const graph::SceneGraph& core);

// Masks travel run-length encoded (mask_runs); throws std::invalid_argument for
// runs that do not cover width x height, a NaN box or an empty category.
graph::FrameDetections FromWire(const mqa::msg::Detections& wire);
mqa::msg::Detections ToWire(const graph::FrameDetections& core, const std::string& backend);

}  // namespace mqa::dds
