#include "components/sim/sim_node.h"

#include <cmath>
#include <filesystem>

#include "components/common/dds/conversions.h"

namespace mqa::sim_node {

namespace {
constexpr const char* kCameraFrame = "camera_color_optical_frame";
constexpr const char* kInitialEpisode = "initial";

// "initial scene seed 1 (easy) as episode 'initial'"
std::string InitialSceneText(const InitialReset& r) {
  return "initial scene seed " + std::to_string(r.seed) + " (" +
         (r.difficulty == sim::Difficulty::kHard ? "hard" : "easy") + ") as episode '" +
         kInitialEpisode + "'";
}

}  // namespace

// ---- options ---------------------------------------------------------------

SimNodeOptions SimNodeOptions::Load(ConfigReader& config, const ComponentArgs& args) {
  SimNodeOptions o;
  o.node = NodeOptions::LoadComponent(config, args.domain_id, "sim");
  ConfigReader sim = config.Child("sim");
  o.core.world.catalogue_path = sim.GetString("catalogue", "");
  o.core.urdf_path = sim.GetString("urdf", "");
  // A missing file is this config's error: name the line that points to it.
  const auto require_file = [&](const char* key, const std::string& path) {
    std::error_code ec;
    if (!path.empty() && !std::filesystem::is_regular_file(path, ec)) {
      sim.Fail(key, "no such file '" + path + "' (relative to the working directory " +
                        std::filesystem::current_path(ec).string() + ")");
    }
  };
  require_file("catalogue", o.core.world.catalogue_path);
  require_file("urdf", o.core.urdf_path);
  o.core.renderer.rgb_noise_stddev = sim.GetDouble("rgb_noise_stddev", 0.0, 0.0, 100.0);
  o.core.renderer.depth_noise_m = sim.GetDouble("depth_noise_m", 0.0, 0.0, 0.1);
  o.core.renderer.noise_seed = static_cast<uint64_t>(sim.GetInt("noise_seed", 0, 0));
  o.publish_instances = sim.GetBool("publish_instances", true);
  if (sim.Has("initial_reset")) {
    ConfigReader reset = sim.Child("initial_reset");
    InitialReset r;
    r.seed = static_cast<uint64_t>(reset.GetInt("seed", 1, 0));
    const std::string difficulty = reset.GetChoice("difficulty", {"easy", "hard"}, "easy");
    r.difficulty = sim::ParseDifficulty(difficulty);
    reset.Finish();
    o.initial_reset = r;
  }
  sim.Finish();
  return o;
}

// ---- conversions -------------------------------------------------------------

mqa::msg::GroundTruth ToWire(const sim::FrameTruth& truth, const std::string& episode_id,
                             uint32_t step) {
  mqa::msg::GroundTruth g;
  g.header().stamp(dds::WireNow());
  g.header().frame_id("world");
  g.episode_id(episode_id);
  g.step(step);
  for (const auto& o : truth.objects) {
    mqa::msg::ObjectTruth w;
    w.id(o.id);
    w.category(o.category);
    const Eigen::Vector3d p = o.X_WO.translation();
    w.p_WO().x(p.x());
    w.p_WO().y(p.y());
    w.p_WO().z(p.z());
    const Eigen::Quaterniond q(o.X_WO.rotation());
    w.q_WO().w(q.w());
    w.q_WO().x(q.x());
    w.q_WO().y(q.y());
    w.q_WO().z(q.z());
    w.visible_fraction(static_cast<float>(o.visible_fraction));
    w.visible_pixels(static_cast<uint32_t>(o.visible_pixels));
    w.alone_pixels(static_cast<uint32_t>(o.alone_pixels));
    w.bbox().x(static_cast<float>(o.bbox_x));
    w.bbox().y(static_cast<float>(o.bbox_y));
    w.bbox().width(static_cast<float>(o.bbox_w));
    w.bbox().height(static_cast<float>(o.bbox_h));
    w.occluders(o.occluders);
    g.objects().push_back(std::move(w));
  }
  for (const auto& r : truth.relations) {
    mqa::msg::RelationTruth w;
    w.src(r.src);
    w.dst(r.dst);
    w.relation(r.relation == sim::Relation::kAbove   ? mqa::msg::RELATION_ABOVE
               : r.relation == sim::Relation::kBelow ? mqa::msg::RELATION_BELOW
                                                     : mqa::msg::RELATION_NEARBY);
    g.relations().push_back(w);
  }
  return g;
}

sensor_msgs::msg::CameraInfo ToWire(const sim::CameraInfoArrays& info) {
  sensor_msgs::msg::CameraInfo c;
  c.header().frame_id(kCameraFrame);
  c.width(static_cast<uint32_t>(info.width));
  c.height(static_cast<uint32_t>(info.height));
  c.distortion_model("plumb_bob");
  c.d(std::vector<double>(info.D.begin(), info.D.end()));
  c.k(info.K);
  c.r(info.R);
  c.p(info.P);
  return c;
}

// ---- node ----------------------------------------------------------------------

SimNode::SimNode(SimNodeOptions options)
    : Node(options.node),
      options_(std::move(options)),
      core_(std::make_unique<SimCore>(options_.core)),
      color_pub_(participant(), dds::topics::kColorImage),
      depth_pub_(participant(), dds::topics::kDepthImage),
      color_info_pub_(participant(), dds::topics::kColorCameraInfo),
      depth_info_pub_(participant(), dds::topics::kDepthCameraInfo),
      joints_pub_(participant(), dds::topics::kJointStates),
      truth_pub_(participant(), dds::topics::kGroundTruthObjects),
      instances_pub_(participant(), dds::topics::kGroundTruthInstances),
      status_pub_(participant(), dds::topics::kSimStatus),
      observation_pub_(participant(), dds::topics::kObservation) {
  // Latest-state topics first: late joiners get the intrinsics at once.
  sensor_msgs::msg::CameraInfo info = ToWire(core_->camera().CameraInfo());
  info.header().stamp(dds::WireNow());
  color_info_pub_.Publish(info);
  depth_info_pub_.Publish(info);
  PublishJointState();
  // A (re)started sim holds no episode: say so, so that a planner whose episode was lost
  // learns it from the status instead of finding another scene under its feet.
  if (options_.initial_reset) {
    PublishStatus("", 0, 0, mqa::msg::SIM_IDLE,
                  "the simulator (re)started: any earlier episode is lost; loading the " +
                      InitialSceneText(*options_.initial_reset));
  } else {
    PublishStatus("", 0, 0, mqa::msg::SIM_IDLE,
                  "no scene: the simulator (re)started and any earlier episode is lost; send an "
                  "EpisodeControl reset");
  }

  // The initial scene is queued before the control subscription exists, so a reset that comes
  // in at once runs after it and is the scene that stays (qa_system_test failed 2 runs in 8 when
  // a reset sent as soon as the control reader matched ran first, and 'initial' replaced it).
  if (options_.initial_reset) {
    const InitialReset r = *options_.initial_reset;
    work_.Post([this, r] {
      DoReset(kInitialEpisode, r.seed,
              r.difficulty == sim::Difficulty::kHard ? mqa::msg::DIFFICULTY_HARD
                                                     : mqa::msg::DIFFICULTY_EASY,
              InitialSceneText(r) + " (the simulator (re)started; any earlier episode is lost)");
    });
  }
  // Subscriptions only post work; the worker owns the core.
  control_sub_ = std::make_unique<dds::Subscriber<mqa::msg::EpisodeControlPubSubType>>(
      participant(), dds::topics::kEpisodeControl,
      [this](const mqa::msg::EpisodeControl& c, const dds::ReceiveInfo&) {
        health().CountIn();
        if (c.command() != mqa::msg::EPISODE_RESET) {
          PublishStatus(c.episode_id(), 0, 0, mqa::msg::SIM_ERROR,
                        "episode_control: unknown command " + std::to_string(c.command()));
          health().CountError("unknown episode command");
          return;
        }
        work_.Post([this, c] { DoReset(c.episode_id(), c.seed(), c.difficulty()); });
      });
  trajectory_sub_ = std::make_unique<dds::Subscriber<mqa::msg::JointTrajectoryPubSubType>>(
      participant(), dds::topics::kJointTrajectory,
      [this](const mqa::msg::JointTrajectory& t, const dds::ReceiveInfo&) {
        health().CountIn();
        work_.Post([this, t] { DoTrajectory(t); });
      });
  health().SetState(HealthState::kOk);
}

SimNode::~SimNode() {
  // Stop taking work, finish the job in hand, then the endpoints go.
  control_sub_.reset();
  trajectory_sub_.reset();
  work_.Stop();
  StopHealth();
}

void SimNode::DoReset(const std::string& episode_id, uint64_t seed, uint8_t difficulty,
                      const std::string& note) {
  if (difficulty != mqa::msg::DIFFICULTY_EASY && difficulty != mqa::msg::DIFFICULTY_HARD) {
    PublishStatus(
        episode_id, 0, 0, mqa::msg::SIM_ERROR,
        "episode_control: unknown difficulty " + std::to_string(difficulty) + " (0 easy, 1 hard)");
    health().CountError("unknown difficulty");
    return;
  }
  PublishStatus(episode_id, 0, 0, mqa::msg::SIM_BUSY, "resetting");
  try {
    const SimFrame f = core_->Reset(
        episode_id, seed,
        difficulty == mqa::msg::DIFFICULTY_HARD ? sim::Difficulty::kHard : sim::Difficulty::kEasy);
    PublishJointState();
    PublishFrame(f, 0, {}, note);
  } catch (const std::exception& e) {
    health().CountError(e.what());
    PublishStatus(episode_id, 0, 0, mqa::msg::SIM_ERROR, std::string("reset failed: ") + e.what());
  }
}

void SimNode::DoTrajectory(const mqa::msg::JointTrajectory& wire) {
  PublishStatus(wire.episode_id(), wire.step(), wire.action_id(), mqa::msg::SIM_BUSY, "moving");
  try {
    if (core_->has_scene() && !wire.episode_id().empty() &&
        wire.episode_id() != core_->episode_id()) {
      throw std::invalid_argument("trajectory for episode '" + wire.episode_id() +
                                  "' but the scene is episode '" + core_->episode_id() + "'");
    }
    const MotionResult m = core_->ExecuteTrajectory(dds::FromWire(wire));
    PublishJointState();
    PublishFrame(m.after, m.action_id, m.moved_ids);
  } catch (const std::exception& e) {
    health().CountError(e.what());
    PublishStatus(wire.episode_id(), wire.step(), wire.action_id(), mqa::msg::SIM_ERROR, e.what());
  }
}

void SimNode::PublishFrame(const SimFrame& f, uint64_t action_id, const std::vector<int>& moved,
                           const std::string& note) {
  // Frames of a settled scene with the arm at home: images, truth, then status.
  const auto stamp = dds::WireNow();
  dds::FillImage(static_cast<uint32_t>(f.frame.rgb.width),
                 static_cast<uint32_t>(f.frame.rgb.height), "rgb8", f.frame.rgb.data.data(),
                 color_msg_);
  color_msg_.header().stamp(stamp);
  color_msg_.header().frame_id(kCameraFrame);
  dds::FillImage(static_cast<uint32_t>(f.frame.depth_m.width),
                 static_cast<uint32_t>(f.frame.depth_m.height), "32FC1",
                 f.frame.depth_m.data.data(), depth_msg_);
  depth_msg_.header().stamp(stamp);
  depth_msg_.header().frame_id(kCameraFrame);
  color_pub_.Publish(color_msg_);
  depth_pub_.Publish(depth_msg_);

  // The same frame, tied to its episode and step, for late joiners and step-exact consumers.
  observation_msg_.header().stamp(stamp);
  observation_msg_.header().frame_id(kCameraFrame);
  observation_msg_.episode_id(f.episode_id);
  observation_msg_.step(f.step);
  observation_msg_.action_id(action_id);
  observation_msg_.color(color_msg_);
  observation_msg_.depth(depth_msg_);
  observation_pub_.Publish(observation_msg_);

  // Truth carries its own instance image so that it joins the frame by step.
  dds::FillImage(static_cast<uint32_t>(f.frame.ids.width),
                 static_cast<uint32_t>(f.frame.ids.height), "16UC1", f.frame.ids.data.data(),
                 instances_msg_);
  instances_msg_.header().stamp(stamp);
  instances_msg_.header().frame_id(kCameraFrame);
  if (options_.publish_instances) instances_pub_.Publish(instances_msg_);
  mqa::msg::GroundTruth truth = ToWire(f.truth, f.episode_id, f.step);
  truth.header().stamp(stamp);
  truth.instances(instances_msg_);
  truth_pub_.Publish(truth);
  for (int i = 0; i < 4 + static_cast<int>(options_.publish_instances); ++i) health().CountOut();
  std::string message = f.settled ? "settled" : "settle time cap reached; frame published anyway";
  if (!note.empty()) message += ": " + note;
  PublishStatus(f.episode_id, f.step, action_id, mqa::msg::SIM_SETTLED, message, f.settle_time_s,
                f.wall_time_s, moved);
}

void SimNode::PublishStatus(const std::string& episode_id, uint32_t step, uint64_t action_id,
                            uint8_t state, const std::string& message, double settle_s,
                            double wall_s, const std::vector<int>& moved) {
  mqa::msg::SimStatus s;
  s.episode_id(episode_id);
  s.step(step);
  s.action_id(action_id);
  s.state(state);
  s.message(message);
  s.settle_time_s(settle_s);
  s.wall_time_s(wall_s);
  s.objects_moved(std::vector<int32_t>(moved.begin(), moved.end()));
  status_pub_.Publish(s);
  health().CountOut();
}

void SimNode::PublishJointState() {
  sensor_msgs::msg::JointState js;
  js.header().stamp(dds::WireNow());
  js.name(core_->joint_names());
  const Eigen::VectorXd& q = core_->q();
  js.position(std::vector<double>(q.data(), q.data() + q.size()));
  js.velocity(std::vector<double>(q.size(), 0.0));
  joints_pub_.Publish(js);
  health().CountOut();
}

}  // namespace mqa::sim_node
