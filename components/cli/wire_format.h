#pragma once
// Human-readable and JSON renderings of wire messages, for `mqa topic echo`,
// `mqa ask` and `mqa graph`. Images and large arrays are summarised.

#include <string>

#include "mqa/msg/ActionResult.h"
#include "mqa/msg/Answer.h"
#include "mqa/msg/ComponentHealth.h"
#include "mqa/msg/Detections.h"
#include "mqa/msg/EpisodeControl.h"
#include "mqa/msg/GroundTruth.h"
#include "mqa/msg/JointTrajectory.h"
#include "mqa/msg/PushAction.h"
#include "mqa/msg/Question.h"
#include "mqa/msg/SceneGraph.h"
#include "mqa/msg/SimStatus.h"
#include "sensor_msgs/msg/CameraInfo.h"
#include "sensor_msgs/msg/Image.h"
#include "sensor_msgs/msg/JointState.h"

namespace mqa::cli {

std::string Format(const sensor_msgs::msg::Image& m);
std::string Format(const sensor_msgs::msg::CameraInfo& m);
std::string Format(const sensor_msgs::msg::JointState& m);
std::string Format(const mqa::msg::Question& m);
std::string Format(const mqa::msg::Answer& m);
std::string Format(const mqa::msg::PushAction& m);
std::string Format(const mqa::msg::ActionResult& m);
std::string Format(const mqa::msg::SceneGraph& m);
std::string Format(const mqa::msg::Detections& m);
std::string Format(const mqa::msg::EpisodeControl& m);
std::string Format(const mqa::msg::JointTrajectory& m);
std::string Format(const mqa::msg::ComponentHealth& m);
std::string Format(const mqa::msg::GroundTruth& m);
std::string Format(const mqa::msg::SimStatus& m);

std::string RelationName(uint8_t relation);
std::string SceneGraphToJson(const mqa::msg::SceneGraph& g);
std::string SceneGraphToDot(const mqa::msg::SceneGraph& g);

}  // namespace mqa::cli
