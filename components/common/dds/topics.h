#pragma once
// Every topic of mqa, in one place. Names follow ROS 2 on the wire: the `rt/`
// prefix marks a ROS topic, so `ros2 topic echo /camera/color/image_raw` would
// read rt/camera/color/image_raw. Each entry names its wire type and the QoS
// profile (components/common/dds/qos_profiles.h) both ends must use.

#include <array>
#include <chrono>
#include <string_view>
#include <thread>

namespace mqa::dds {

// kResult: the outcome of a command (ActionResult, Answer, ExplorationStatus) is kept by the
// writer, so a caller whose reader matches only after the outcome was written (discovery is
// not symmetric, and slow on a lossy link or with many callers starting at once) still gets it.
enum class QosProfile { kSensorData, kCommand, kLatestState, kResult };

struct TopicInfo {
  std::string_view name;       // on the wire, with the rt/ prefix
  std::string_view type_name;  // ROS 2 type name on the wire (fastddsgen -typeros2)
  QosProfile qos;
  std::string_view description;
};

namespace topics {
inline constexpr std::string_view kQuestion = "rt/mqa/question";
inline constexpr std::string_view kAnswer = "rt/mqa/answer";
inline constexpr std::string_view kColorImage = "rt/camera/color/image_raw";
inline constexpr std::string_view kDepthImage = "rt/camera/depth/image_raw";
inline constexpr std::string_view kColorCameraInfo = "rt/camera/color/camera_info";
inline constexpr std::string_view kDepthCameraInfo = "rt/camera/depth/camera_info";
inline constexpr std::string_view kJointStates = "rt/joint_states";
inline constexpr std::string_view kSceneGraph = "rt/mqa/scene_graph";
inline constexpr std::string_view kDetections = "rt/mqa/detections";
inline constexpr std::string_view kPushAction = "rt/mqa/push_action";
inline constexpr std::string_view kActionResult = "rt/mqa/action_result";
inline constexpr std::string_view kEpisodeControl = "rt/mqa/episode_control";
inline constexpr std::string_view kJointTrajectory = "rt/mqa/joint_trajectory";
inline constexpr std::string_view kSimStatus = "rt/mqa/sim/status";
inline constexpr std::string_view kGroundTruthObjects = "rt/mqa/ground_truth/objects";
inline constexpr std::string_view kGroundTruthInstances = "rt/mqa/ground_truth/instances";
inline constexpr std::string_view kHealth = "rt/mqa/health";
inline constexpr std::string_view kObservation = "rt/mqa/observation";
inline constexpr std::string_view kExplorationRequest = "rt/mqa/exploration/request";
inline constexpr std::string_view kExplorationStatus = "rt/mqa/exploration/status";
}  // namespace topics

// The topic table (README's is generated from the same facts).
inline constexpr std::array<TopicInfo, 20> kTopics{{
    {topics::kQuestion, "mqa::msg::dds_::Question_", QosProfile::kCommand,
     "questions in natural language"},
    {topics::kAnswer, "mqa::msg::dds_::Answer_", QosProfile::kResult,
     "answers (or errors) by question id (kept: an asker whose reader matched late gets it)"},
    {topics::kColorImage, "sensor_msgs::msg::dds_::Image_", QosProfile::kSensorData,
     "224x224 rgb8, settled scenes only"},
    {topics::kDepthImage, "sensor_msgs::msg::dds_::Image_", QosProfile::kSensorData,
     "224x224 32FC1 metres (REP 118)"},
    {topics::kColorCameraInfo, "sensor_msgs::msg::dds_::CameraInfo_", QosProfile::kLatestState,
     "pinhole intrinsics"},
    {topics::kDepthCameraInfo, "sensor_msgs::msg::dds_::CameraInfo_", QosProfile::kLatestState,
     "pinhole intrinsics (registered to colour)"},
    {topics::kJointStates, "sensor_msgs::msg::dds_::JointState_", QosProfile::kSensorData,
     "UR5 joint positions"},
    {topics::kSceneGraph, "mqa::msg::dds_::SceneGraph_", QosProfile::kLatestState,
     "latest dynamic scene graph"},
    {topics::kDetections, "mqa::msg::dds_::Detections_", QosProfile::kLatestState,
     "perception output per settled frame (a late graph store gets the current one)"},
    {topics::kPushAction, "mqa::msg::dds_::PushAction_", QosProfile::kCommand,
     "push requests on the 28x28 grid"},
    {topics::kActionResult, "mqa::msg::dds_::ActionResult_", QosProfile::kResult,
     "accepted / rejected with reason (kept: a late-matching caller gets it by action id)"},
    {topics::kEpisodeControl, "mqa::msg::dds_::EpisodeControl_", QosProfile::kCommand,
     "reset the scene with a seed and difficulty"},
    {topics::kJointTrajectory, "mqa::msg::dds_::JointTrajectory_", QosProfile::kCommand,
     "driver -> sim arm motion"},
    {topics::kSimStatus, "mqa::msg::dds_::SimStatus_", QosProfile::kLatestState,
     "settled / busy after each motion"},
    {topics::kGroundTruthObjects, "mqa::msg::dds_::GroundTruth_", QosProfile::kLatestState,
     "simulation truth (training and evaluation only)"},
    {topics::kGroundTruthInstances, "sensor_msgs::msg::dds_::Image_", QosProfile::kSensorData,
     "16UC1 instance ids (training and evaluation only)"},
    {topics::kHealth, "mqa::msg::dds_::ComponentHealth_", QosProfile::kSensorData,
     "1 Hz heartbeat of every component"},
    {topics::kObservation, "mqa::msg::dds_::Observation_", QosProfile::kLatestState,
     "latest settled RGB-D frame with its episode and step"},
    {topics::kExplorationRequest, "mqa::msg::dds_::ExplorationRequest_", QosProfile::kCommand,
     "QA service -> planner: explore for one question"},
    {topics::kExplorationStatus, "mqa::msg::dds_::ExplorationStatus_", QosProfile::kResult,
     "planner -> QA service: exploring / done / failed (kept, as answers)"},
}};

// nullptr when `name` is not an mqa topic. Accepts the name with or without `rt/`
// and with a leading '/' (ROS style): "/mqa/question" finds rt/mqa/question.
const TopicInfo* FindTopic(std::string_view name);

// The QoS profile of a topic in the table; throws std::invalid_argument for a
// topic outside it (pass a profile explicitly there).
QosProfile ProfileOfTopic(std::string_view name);

// Polls `done` every 5 ms until it holds or `timeout_s` passes; returns done().
template <class Predicate>
bool WaitUntil(Predicate done, double timeout_s);

template <class Predicate>
bool WaitUntil(Predicate done, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline) return done();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

}  // namespace mqa::dds
