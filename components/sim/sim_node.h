#pragma once
// SimNode: the simulation component on DDS. A thin shell around SimCore.
//
// Subscribes  rt/mqa/episode_control  (reset with seed and difficulty)
//             rt/mqa/joint_trajectory (from the UR driver)
// Publishes   rt/camera/color/image_raw, rt/camera/depth/image_raw (settled scenes
//             only, arm out of view), rt/camera/{color,depth}/camera_info,
//             rt/joint_states, rt/mqa/ground_truth/{objects,instances},
//             rt/mqa/observation (the settled RGB-D frame with episode and step, reliable +
//             transient local: late joiners get the current frame),
//             rt/mqa/sim/status (BUSY while working, then SETTLED or ERROR).
// Per settled frame the order is: images, observation, truth (with its instance image), status;
// all carry the same header stamp, and observation/truth/status the same episode and step.
// Work runs on one worker thread, never in a DDS callback; a bad message gives
// an ERROR status naming the problem and changes nothing.
// At start-up (a first start or a restart: the sim cannot tell them apart) the status says
// that any earlier episode is lost: IDLE "no scene: ...; send an EpisodeControl reset", or,
// with sim.initial_reset, IDLE "... loading the initial scene seed N (easy) as episode
// 'initial'" and then SETTLED "settled: initial scene seed N (easy) as episode 'initial' ...".

#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "components/common/config/config.h"
#include "components/common/dds/publisher.h"
#include "components/common/dds/subscriber.h"
#include "components/common/dds/trajectory_wire.h"
#include "components/common/node/component_main.h"
#include "components/common/node/node.h"
#include "components/common/node/work_queue.h"
#include "components/sim/core/sim_core.h"
#include "mqa/msg/EpisodeControlPubSubTypes.h"
#include "mqa/msg/GroundTruthPubSubTypes.h"
#include "mqa/msg/JointTrajectoryPubSubTypes.h"
#include "mqa/msg/ObservationPubSubTypes.h"
#include "mqa/msg/SimStatusPubSubTypes.h"
#include "sensor_msgs/msg/CameraInfoPubSubTypes.h"
#include "sensor_msgs/msg/ImagePubSubTypes.h"
#include "sensor_msgs/msg/JointStatePubSubTypes.h"

namespace mqa::sim_node {

struct InitialReset {
  uint64_t seed = 1;
  sim::Difficulty difficulty = sim::Difficulty::kEasy;
};

struct SimNodeOptions {
  NodeOptions node;
  SimCoreOptions core;
  bool publish_instances = true;
  std::optional<InitialReset> initial_reset;  // publish a scene at start-up

  // deploy/sim.yaml: `dds:` (NodeOptions) and `sim:` (catalogue, urdf,
  // rgb_noise_stddev, depth_noise_m, noise_seed, publish_instances, initial_reset).
  static SimNodeOptions Load(ConfigReader& config, const ComponentArgs& args);
};

class SimNode : public Node {
 public:
  explicit SimNode(SimNodeOptions options);
  ~SimNode() override;

  // Called on the worker thread (public for tests that run the node in-process).
  // `note` is appended to the SETTLED status message (the initial scene says what it is).
  void DoReset(const std::string& episode_id, uint64_t seed, uint8_t difficulty,
               const std::string& note = "");
  void DoTrajectory(const mqa::msg::JointTrajectory& trajectory);

 private:
  void PublishFrame(const SimFrame& frame, uint64_t action_id, const std::vector<int>& moved,
                    const std::string& note = "");
  void PublishStatus(const std::string& episode_id, uint32_t step, uint64_t action_id,
                     uint8_t state, const std::string& message, double settle_s = 0,
                     double wall_s = 0, const std::vector<int>& moved = {});
  void PublishJointState();

  SimNodeOptions options_;
  std::unique_ptr<SimCore> core_;  // touched on the worker thread only
  dds::Publisher<sensor_msgs::msg::ImagePubSubType> color_pub_;
  dds::Publisher<sensor_msgs::msg::ImagePubSubType> depth_pub_;
  dds::Publisher<sensor_msgs::msg::CameraInfoPubSubType> color_info_pub_;
  dds::Publisher<sensor_msgs::msg::CameraInfoPubSubType> depth_info_pub_;
  dds::Publisher<sensor_msgs::msg::JointStatePubSubType> joints_pub_;
  dds::Publisher<mqa::msg::GroundTruthPubSubType> truth_pub_;
  dds::Publisher<sensor_msgs::msg::ImagePubSubType> instances_pub_;
  dds::Publisher<mqa::msg::SimStatusPubSubType> status_pub_;
  dds::Publisher<mqa::msg::ObservationPubSubType> observation_pub_;
  // Reused wire messages (no allocation per frame once sized).
  sensor_msgs::msg::Image color_msg_, depth_msg_, instances_msg_;
  mqa::msg::Observation observation_msg_;
  WorkQueue work_;
  std::unique_ptr<dds::Subscriber<mqa::msg::EpisodeControlPubSubType>> control_sub_;
  std::unique_ptr<dds::Subscriber<mqa::msg::JointTrajectoryPubSubType>> trajectory_sub_;
};

// Wire <-> core conversions (public for tests).
mqa::msg::GroundTruth ToWire(const sim::FrameTruth& truth, const std::string& episode_id,
                             uint32_t step);
sensor_msgs::msg::CameraInfo ToWire(const sim::CameraInfoArrays& info);

}  // namespace mqa::sim_node
