#pragma once
// JSON form of a frame's ground truth (ground_truth.json of `mqa sim snapshot`,
// the dataset tool). Poses are {"p": [x, y, z] (m), "q": [w, x, y, z]}.

#include <nlohmann/json.hpp>

#include "simulation/ground_truth/ground_truth.h"

namespace mqa::sim {

nlohmann::json PoseToJson(const Eigen::Isometry3d& X);
nlohmann::json FrameTruthToJson(const FrameTruth& truth);

}  // namespace mqa::sim
