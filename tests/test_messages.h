#pragma once
// One known sample of every wire type, shared by the DDS tests and dds_peer so
// the receiving side can compare what arrived with what was sent.

#include <vector>

#include "components/common/dds/conversions.h"
#include "mqa/msg/ActionResultPubSubTypes.h"
#include "mqa/msg/AnswerPubSubTypes.h"
#include "mqa/msg/ComponentHealthPubSubTypes.h"
#include "mqa/msg/DetectionsPubSubTypes.h"
#include "mqa/msg/EpisodeControlPubSubTypes.h"
#include "mqa/msg/GroundTruthPubSubTypes.h"
#include "mqa/msg/JointTrajectoryPubSubTypes.h"
#include "mqa/msg/PushActionPubSubTypes.h"
#include "mqa/msg/QuestionPubSubTypes.h"
#include "mqa/msg/SceneGraphPubSubTypes.h"
#include "mqa/msg/SimStatusPubSubTypes.h"
#include "sensor_msgs/msg/CameraInfoPubSubTypes.h"
#include "sensor_msgs/msg/ImagePubSubTypes.h"
#include "sensor_msgs/msg/JointStatePubSubTypes.h"

namespace mqa::testmsg {

inline sensor_msgs::msg::Image Image() {
  sensor_msgs::msg::Image m;
  m.header().frame_id("camera_color_optical_frame");
  std::vector<uint8_t> pixels(224 * 224 * 3);
  for (size_t i = 0; i < pixels.size(); ++i) pixels[i] = static_cast<uint8_t>(i * 31);
  dds::FillImage(224, 224, "rgb8", pixels.data(), m);
  return m;
}
inline sensor_msgs::msg::Image DepthImage() {
  sensor_msgs::msg::Image m;
  m.header().frame_id("camera_color_optical_frame");
  std::vector<float> depth(224 * 224, 0.95f);
  dds::FillImage(224, 224, "32FC1", depth.data(), m);
  return m;
}
inline sensor_msgs::msg::CameraInfo CameraInfo() {
  sensor_msgs::msg::CameraInfo m;
  m.width(224);
  m.height(224);
  m.distortion_model("plumb_bob");
  m.k({373.33, 0, 111.5, 0, 373.33, 111.5, 0, 0, 1});
  return m;
}
inline sensor_msgs::msg::JointState JointState() {
  sensor_msgs::msg::JointState m;
  m.name({"shoulder_pan_joint", "shoulder_lift_joint"});
  m.position({0.5, -1.5});
  return m;
}
inline mqa::msg::Question Question() {
  mqa::msg::Question m;
  m.question_id("q-peer");
  m.text("Is there a pen under the notebook?");
  m.max_steps(5);
  return m;
}
inline mqa::msg::Answer Answer() {
  mqa::msg::Answer m;
  m.question_id("q-peer");
  m.answer_text("yes");
  m.evidence_object_ids({3, 4});
  return m;
}
inline mqa::msg::PushAction PushAction() {
  mqa::msg::PushAction m;
  m.action_id(11);
  m.grid_x(14);
  m.grid_y(3);
  m.direction(6);
  return m;
}
inline mqa::msg::ActionResult ActionResult() {
  mqa::msg::ActionResult m;
  m.action_id(11);
  m.accepted(true);
  m.objects_moved({2});
  return m;
}
inline mqa::msg::SceneGraph SceneGraph() {
  mqa::msg::SceneGraph m;
  m.episode_id("ep-peer");
  mqa::msg::SceneNode n;
  n.id(1);
  n.category("clock");
  m.nodes({n});
  return m;
}
inline mqa::msg::Detections Detections() {
  mqa::msg::Detections m;
  mqa::msg::Detection d;
  d.category("key");
  d.score(0.75f);
  m.detections({d});
  return m;
}
inline mqa::msg::EpisodeControl EpisodeControl() {
  mqa::msg::EpisodeControl m;
  m.seed(1234);
  m.difficulty(mqa::msg::DIFFICULTY_HARD);
  return m;
}
inline mqa::msg::JointTrajectory JointTrajectory() {
  mqa::msg::JointTrajectory m;
  m.joint_names({"a"});
  mqa::msg::JointTrajectoryPoint p;
  p.positions({0.25});
  m.points({p});
  return m;
}
inline mqa::msg::ComponentHealth ComponentHealth() {
  mqa::msg::ComponentHealth m;
  m.component_name("peer");
  m.state(mqa::msg::HEALTH_OK);
  return m;
}
inline mqa::msg::GroundTruth GroundTruth() {
  mqa::msg::GroundTruth m;
  mqa::msg::ObjectTruth o;
  o.id(9);
  o.category("cup");
  m.objects({o});
  return m;
}
inline mqa::msg::SimStatus SimStatus() {
  mqa::msg::SimStatus m;
  m.state(mqa::msg::SIM_SETTLED);
  m.message("settled");
  return m;
}

}  // namespace mqa::testmsg
