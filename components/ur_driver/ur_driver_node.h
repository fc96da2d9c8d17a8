#pragma once
// UrDriverNode: the UR driver on DDS, a thin shell around UrDriverCore.
//
// Subscribes  rt/mqa/push_action, rt/mqa/observation (the latest settled frame with its
//             episode and step; transient local, so a restarted driver gets it at once),
//             rt/mqa/sim/status (sim backend: when the motion settled),
//             rt/mqa/health (sim backend: the sim's heartbeat, component_name "sim")
// Publishes   rt/mqa/action_result (accepted, or rejected with a reason),
//             rt/mqa/joint_trajectory (sim backend)
// The urscript backend sends the program to robot_host:robot_port instead.
// A push that arrives before any frame is rejected ("no depth image yet"). A push is never
// planned on a stale frame: after a push the driver plans the next one only on the frame
// that followed it (Observation.action_id), waiting up to frame_timeout_s for it; a push
// naming another episode than the frame's is rejected.
// While a sim-backend trajectory is in flight the driver watches the sim's heartbeat: when no
// health of component "sim" arrived for sim_health_timeout_s (counted from the later of the
// last heartbeat and the trajectory's send), or the sim reports STOPPING, the push is rejected
// at once (REJECT_EXECUTION_FAILED, the reason naming the sim) instead of after sim_timeout_s.

#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "components/common/config/config.h"
#include "components/common/dds/publisher.h"
#include "components/common/dds/subscriber.h"
#include "components/common/node/component_main.h"
#include "components/common/node/node.h"
#include "components/common/node/work_queue.h"
#include "components/ur_driver/core/ur_driver_core.h"
#include "mqa/msg/ActionResultPubSubTypes.h"
#include "mqa/msg/ComponentHealthPubSubTypes.h"
#include "mqa/msg/JointTrajectoryPubSubTypes.h"
#include "mqa/msg/ObservationPubSubTypes.h"
#include "mqa/msg/PushActionPubSubTypes.h"
#include "mqa/msg/SimStatusPubSubTypes.h"
#include "sensor_msgs/msg/ImagePubSubTypes.h"

namespace mqa::ur_driver {

struct UrDriverNodeOptions {
  NodeOptions node;
  UrDriverOptions driver;
  double sim_timeout_s = 60.0;   // a trajectory with no SETTLED/ERROR status by then fails
  double frame_timeout_s = 5.0;  // how long a push waits for the frame after the last push
  // A trajectory in flight fails when the sim's heartbeat (rt/mqa/health) is silent this long;
  // must exceed the sim's dds.health_period_s (1 s in deploy/sim.yaml).
  double sim_health_timeout_s = 3.0;

  // deploy/ur_driver.yaml: `dds:` and `driver:` (backend, robot_host, robot_port,
  // connect_timeout_ms, send_timeout_ms, sim_timeout_s, sim_health_timeout_s, frame_timeout_s,
  // joint_speed_rad_s, ...).
  static UrDriverNodeOptions Load(ConfigReader& config, const ComponentArgs& args);
};

class UrDriverNode : public Node {
 public:
  explicit UrDriverNode(UrDriverNodeOptions options);
  ~UrDriverNode() override;

 private:
  void OnPush(const mqa::msg::PushAction& action);
  void OnSimStatus(const mqa::msg::SimStatus& status);
  void OnHealth(const mqa::msg::ComponentHealth& health);
  void WatchdogLoop();
  void Publish(const ActionResultCore& result);

  UrDriverNodeOptions options_;
  dds::Publisher<mqa::msg::ActionResultPubSubType> result_pub_;
  dds::Publisher<mqa::msg::JointTrajectoryPubSubType> trajectory_pub_;
  std::mutex mutex_;  // guards core_, depth_, deadline_
  UrDriverCore core_;
  const bool backend_is_sim_;  // the sim backend: watch the sim's heartbeat
  std::optional<sim::DepthImage> depth_;
  std::string frame_episode_;         // episode of depth_
  uint32_t frame_step_ = 0;           // step of depth_
  uint64_t frame_action_id_ = 0;      // the push depth_ followed (0 after a reset)
  uint64_t last_done_action_id_ = 0;  // the last push this driver completed (0: none)
  std::condition_variable frame_cv_;  // a new frame arrived
  std::optional<std::pair<uint64_t, std::chrono::steady_clock::time_point>> deadline_;
  std::chrono::steady_clock::time_point trajectory_sent_;  // of the push in deadline_
  std::chrono::steady_clock::time_point last_sim_health_;  // the sim's last heartbeat
  std::string sim_stopping_;  // non-empty: the sim reported STOPPING (its message)
  WorkQueue work_;
  std::condition_variable cv_;
  bool stopping_ = false;
  std::thread watchdog_;
  std::unique_ptr<dds::Subscriber<mqa::msg::ObservationPubSubType>> observation_sub_;
  std::unique_ptr<dds::Subscriber<mqa::msg::SimStatusPubSubType>> status_sub_;
  std::unique_ptr<dds::Subscriber<mqa::msg::ComponentHealthPubSubType>> health_sub_;
  std::unique_ptr<dds::Subscriber<mqa::msg::PushActionPubSubType>> push_sub_;
};

// Wire <-> core (public for tests). DepthFromWire throws std::invalid_argument
// for anything but a consistent 32FC1 image.
PushActionCore FromWire(const mqa::msg::PushAction& wire);
mqa::msg::ActionResult ToWire(const ActionResultCore& core);
sim::DepthImage DepthFromWire(const sensor_msgs::msg::Image& image);

}  // namespace mqa::ur_driver
