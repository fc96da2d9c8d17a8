#pragma once
// The base every component node is built on (rclcpp-component style): a node
// is a class constructed from an options struct; it owns one DDS participant
// and publishes its ComponentHealth on rt/mqa/health every period.
//
// Member order matters: the health thread stops first, then endpoints, then
// the participant is deleted, so peers unmatch at once.

#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "components/common/config/config.h"
#include "components/common/dds/participant.h"
#include "components/common/dds/publisher.h"
#include "components/common/node/health.h"
#include "mqa/msg/ComponentHealthPubSubTypes.h"

namespace mqa {

struct NodeOptions {
  std::string component_name;
  dds::ParticipantOptions dds;
  double health_period_s = 1.0;

  // Reads the `dds:` section of a component config: domain_id, transport,
  // discovery_server, profiles_xml, lease_duration_s, health_period_s.
  static NodeOptions Load(ConfigReader& dds_section, const std::string& component_name);
  // The `dds:` section of a component config, with --domain-id (when given) on top.
  static NodeOptions LoadComponent(ConfigReader& config, int domain_id_override,
                                   const std::string& component_name);
};

class Node {
 public:
  explicit Node(NodeOptions options);
  virtual ~Node();

  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  dds::Participant& participant() { return *participant_; }
  HealthMonitor& health() { return health_; }
  const NodeOptions& node_options() const { return options_; }

  // Publishes one health sample now (also done periodically).
  void PublishHealth();

 protected:
  // Derived destructors call this first so no health sample reports a
  // half-destroyed node.
  void StopHealth();

 private:
  void HealthLoop();

  NodeOptions options_;
  HealthMonitor health_;
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::Publisher<mqa::msg::ComponentHealthPubSubType>> health_pub_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool stopping_ = false;
  std::thread health_thread_;
};

mqa::msg::ComponentHealth ToWire(const HealthReport& report);

}  // namespace mqa
