#pragma once
// The one JSON spelling of a pose X_AB (frame B in frame A), for every file mqa writes (scene
// files, snapshots, dataset truth): {"p": [x, y, z] (m, p_AB in A), "q_wxyz": [w, x, y, z]
// (unit quaternion of R_AB)}. The key it sits under names the frames, e.g. "X_WO": {...}.

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <string>

namespace mqa {

nlohmann::json PoseToJson(const Eigen::Isometry3d& X);

// Throws std::invalid_argument "<where>: <what>" naming the field: "<where>: not an object",
// "<where>: q_wxyz: missing", "<where>: q_wxyz: must be 4 numbers", "<where>: not a number",
// "<where>: not finite", "<where>: q_wxyz: not a unit quaternion" (|q| off by > 1e-6),
// "<where>: p: must be 3 numbers".
Eigen::Isometry3d PoseFromJson(const nlohmann::json& j, const std::string& where);

}  // namespace mqa
