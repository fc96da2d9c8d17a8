#pragma once
// The one JSON form of a frame's ground truth, for `mqa sim snapshot` (ground_truth.json)
// and the datasets (frames[].truth, simulation/dataset/FORMAT.md):
//   {"objects": [{"id", "category", "X_WO": {"p", "q_wxyz"} (components/common/geometry),
//                 "visible_pixels", "alone_pixels", "visible_fraction", "bbox": [x, y, w, h],
//                 "occluders": [ids], "occluder_pixels": [px]}],
//    "relations": [[src, dst, "above" | "below" | "nearby"]]}

#include <nlohmann/json.hpp>

#include "simulation/ground_truth/ground_truth.h"

namespace mqa::sim {

nlohmann::json FrameTruthToJson(const FrameTruth& truth);

// Also reads what datasets of format version 1 and 2 wrote (a flat "p_WO" and "q_WO" instead
// of "X_WO"; no "occluder_pixels"). Throws std::runtime_error naming what is wrong.
FrameTruth FrameTruthFromJson(const nlohmann::json& j);

}  // namespace mqa::sim
