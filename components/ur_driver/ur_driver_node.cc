#include "components/ur_driver/ur_driver_node.h"

#include <cstring>

#include "components/common/dds/conversions.h"
#include "components/common/dds/trajectory_wire.h"

namespace mqa::ur_driver {

// ---- options -------------------------------------------------------------------

UrDriverNodeOptions UrDriverNodeOptions::Load(ConfigReader& config, const ComponentArgs& args) {
  UrDriverNodeOptions o;
  o.node = NodeOptions::LoadComponent(config, args.domain_id, "ur_driver");
  ConfigReader d = config.Child("driver");
  o.driver.backend = ParseBackend(d.GetChoice("backend", {"sim", "urscript"}, "sim"));
  o.driver.robot_host = d.GetString("robot_host", o.driver.robot_host);
  o.driver.robot_port = static_cast<int>(d.GetInt("robot_port", o.driver.robot_port, 1, 65535));
  o.driver.connect_timeout_ms =
      static_cast<int>(d.GetInt("connect_timeout_ms", o.driver.connect_timeout_ms, 1, 600000));
  o.driver.send_timeout_ms =
      static_cast<int>(d.GetInt("send_timeout_ms", o.driver.send_timeout_ms, 1, 600000));
  UrScriptMotion& m = o.driver.motion;
  m.joint_speed_rad_s = d.GetDouble("joint_speed_rad_s", m.joint_speed_rad_s, 0.01, 3.15);
  m.joint_accel_rad_s2 = d.GetDouble("joint_accel_rad_s2", m.joint_accel_rad_s2, 0.01, 40.0);
  m.tool_speed_m_s = d.GetDouble("tool_speed_m_s", m.tool_speed_m_s, 0.001, 1.0);
  m.tool_accel_m_s2 = d.GetDouble("tool_accel_m_s2", m.tool_accel_m_s2, 0.01, 10.0);
  m.push_speed_m_s = d.GetDouble("push_speed_m_s", m.push_speed_m_s, 0.001, 1.0);
  o.sim_timeout_s = d.GetDouble("sim_timeout_s", o.sim_timeout_s, 1.0, 3600.0);
  o.frame_timeout_s = d.GetDouble("frame_timeout_s", o.frame_timeout_s, 0.0, 600.0);
  o.sim_health_timeout_s = d.GetDouble("sim_health_timeout_s", o.sim_health_timeout_s, 0.1, 3600.0);
  d.Finish();
  return o;
}

// ---- conversions -------------------------------------------------------------------

PushActionCore FromWire(const mqa::msg::PushAction& w) {
  PushActionCore a;
  a.episode_id = w.episode_id();
  a.step = w.step();
  a.action_id = w.action_id();
  a.grid_x = w.grid_x();
  a.grid_y = w.grid_y();
  a.direction = w.direction();
  a.stop = w.stop();
  return a;
}

mqa::msg::ActionResult ToWire(const ActionResultCore& c) {
  mqa::msg::ActionResult w;
  w.episode_id(c.episode_id);
  w.step(c.step);
  w.action_id(c.action_id);
  w.accepted(c.accepted);
  w.reject_code(c.reject_code);
  w.reason(c.reason);
  w.objects_moved(c.objects_moved);
  return w;
}

sim::DepthImage DepthFromWire(const sensor_msgs::msg::Image& image) {
  dds::ValidateImage(image);
  if (image.encoding() != "32FC1") {
    throw std::invalid_argument("depth image: expected 32FC1, got " + image.encoding());
  }
  sim::DepthImage depth(static_cast<int>(image.width()), static_cast<int>(image.height()));
  for (uint32_t v = 0; v < image.height(); ++v) {
    std::memcpy(&depth.data[static_cast<size_t>(v) * image.width()],
                image.data().data() + static_cast<size_t>(v) * image.step(), image.width() * 4);
  }
  return depth;
}

// ---- node -----------------------------------------------------------------------

UrDriverNode::UrDriverNode(UrDriverNodeOptions options)
    : Node(options.node),
      options_(std::move(options)),
      result_pub_(participant(), dds::topics::kActionResult),
      trajectory_pub_(participant(), dds::topics::kJointTrajectory),
      core_(robot::MakeDefaultPushPlanner(), options_.driver),
      backend_is_sim_(options_.driver.backend == Backend::kSim) {
  watchdog_ = std::thread([this] { WatchdogLoop(); });
  observation_sub_ = std::make_unique<dds::Subscriber<mqa::msg::ObservationPubSubType>>(
      participant(), dds::topics::kObservation,
      [this](const mqa::msg::Observation& o, const dds::ReceiveInfo&) {
        health().CountIn();
        try {
          sim::DepthImage depth = DepthFromWire(o.depth());
          {
            std::lock_guard<std::mutex> lock(mutex_);
            depth_ = std::move(depth);
            frame_episode_ = o.episode_id();
            frame_step_ = o.step();
            frame_action_id_ = o.action_id();
            // A new episode: the pushes of the last one are history.
            if (o.action_id() == 0) last_done_action_id_ = 0;
          }
          frame_cv_.notify_all();
        } catch (const std::exception& e) {
          health().CountError(e.what());
        }
      });
  status_sub_ = std::make_unique<dds::Subscriber<mqa::msg::SimStatusPubSubType>>(
      participant(), dds::topics::kSimStatus,
      [this](const mqa::msg::SimStatus& s, const dds::ReceiveInfo&) {
        health().CountIn();
        OnSimStatus(s);
      });
  health_sub_ = std::make_unique<dds::Subscriber<mqa::msg::ComponentHealthPubSubType>>(
      participant(), dds::topics::kHealth,
      [this](const mqa::msg::ComponentHealth& h, const dds::ReceiveInfo&) { OnHealth(h); });
  push_sub_ = std::make_unique<dds::Subscriber<mqa::msg::PushActionPubSubType>>(
      participant(), dds::topics::kPushAction,
      [this](const mqa::msg::PushAction& a, const dds::ReceiveInfo&) {
        health().CountIn();
        work_.Post([this, a] { OnPush(a); });
      });
  health().SetState(HealthState::kOk);
}

UrDriverNode::~UrDriverNode() {
  push_sub_.reset();
  health_sub_.reset();
  status_sub_.reset();
  observation_sub_.reset();
  work_.Stop();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  cv_.notify_all();
  watchdog_.join();
  StopHealth();
}

void UrDriverNode::OnPush(const mqa::msg::PushAction& wire) {
  const PushActionCore action = FromWire(wire);
  DriverResponse r;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    // Plan only on the frame that followed the last completed push (never a stale one).
    const auto fresh = [&] {
      return depth_ && (last_done_action_id_ == 0 || frame_action_id_ == last_done_action_id_);
    };
    if (!action.stop) {
      frame_cv_.wait_for(lock, std::chrono::duration<double>(options_.frame_timeout_s), fresh);
    }
    const auto reject = [&](const std::string& reason) {
      r.result.episode_id = action.episode_id;
      r.result.step = action.step;
      r.result.action_id = action.action_id;
      r.result.accepted = false;
      r.result.reject_code = mqa::msg::REJECT_INVALID;
      r.result.reason = reason;
    };
    if (!depth_ && !action.stop) {
      reject("no depth image received yet (is the sim or camera running?)");
    } else if (!action.stop && !fresh()) {
      reject("no frame after the last push (action " + std::to_string(last_done_action_id_) +
             ") within " + std::to_string(options_.frame_timeout_s) +
             " s: refusing to plan on a stale frame");
    } else if (!action.stop && !action.episode_id.empty() && action.episode_id != frame_episode_) {
      reject("push for episode '" + action.episode_id + "' but the current frame is episode '" +
             frame_episode_ + "'");
    } else {
      r = core_.Handle(action, depth_ ? *depth_ : sim::DepthImage());
    }
    if (!r.final) {
      trajectory_sent_ = std::chrono::steady_clock::now();
      deadline_ = {action.action_id,
                   std::chrono::steady_clock::now() +
                       std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                           std::chrono::duration<double>(options_.sim_timeout_s))};
    }
  }
  cv_.notify_all();
  // Sim backend: the trajectory goes to the sim; the result comes with its status.
  if (!r.final && r.trajectory) {
    robot::JointTrajectory t = *r.trajectory;
    t.episode_id = action.episode_id;
    t.step = action.step;
    t.action_id = action.action_id;
    trajectory_pub_.Publish(dds::ToWire(t));
    health().CountOut();
    return;
  }
  Publish(r.result);
}

void UrDriverNode::OnSimStatus(const mqa::msg::SimStatus& s) {
  if (s.state() != mqa::msg::SIM_SETTLED && s.state() != mqa::msg::SIM_ERROR) return;
  std::optional<ActionResultCore> result;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!deadline_ || deadline_->first != s.action_id()) return;  // not ours
    deadline_.reset();
    // After a settled push only its own frame may plan the next one.
    if (s.state() == mqa::msg::SIM_SETTLED) last_done_action_id_ = s.action_id();
    result = core_.OnTrajectoryDone(s.action_id(), s.state() == mqa::msg::SIM_SETTLED,
                                    s.objects_moved(), s.message());
  }
  Publish(*result);
}

void UrDriverNode::OnHealth(const mqa::msg::ComponentHealth& h) {
  if (h.component_name() != "sim") return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    last_sim_health_ = std::chrono::steady_clock::now();
    sim_stopping_ = h.state() == mqa::msg::HEALTH_STOPPING
                        ? (h.message().empty() ? std::string("stopping") : h.message())
                        : std::string();
  }
  cv_.notify_all();
}

void UrDriverNode::WatchdogLoop() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stopping_) {
    if (deadline_) {
      const auto now = std::chrono::steady_clock::now();
      const auto heard = std::max(last_sim_health_, trajectory_sent_);
      const double silent_s = std::chrono::duration<double>(now - heard).count();
      std::string reason;
      if (backend_is_sim_ && !sim_stopping_.empty()) {
        reason = "the sim stopped while action " + std::to_string(deadline_->first) +
                 " was in flight (health STOPPING: " + sim_stopping_ + ")";
      } else if (backend_is_sim_ && silent_s > options_.sim_health_timeout_s) {
        reason = "the sim went silent while action " + std::to_string(deadline_->first) +
                 " was in flight: no health from component 'sim' for " +
                 std::to_string(options_.sim_health_timeout_s) +
                 " s (sim_health_timeout_s); is the sim running?";
      } else if (now > deadline_->second) {
        reason = "the sim did not report the motion settled within " +
                 std::to_string(options_.sim_timeout_s) + " s";
      }
      if (!reason.empty()) {
        const uint64_t id = deadline_->first;
        deadline_.reset();
        ActionResultCore r = core_.OnTrajectoryDone(id, false, {}, reason);
        lock.unlock();
        Publish(r);
        lock.lock();
        continue;
      }
    }
    cv_.wait_for(lock, std::chrono::milliseconds(100));
  }
}

void UrDriverNode::Publish(const ActionResultCore& result) {
  result_pub_.Publish(ToWire(result));
  health().CountOut();
  if (!result.accepted) health().CountError(result.reason);
}

}  // namespace mqa::ur_driver
