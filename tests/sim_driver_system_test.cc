// The sim node and the UR driver node as separate processes, driven over DDS the
// way the planner will drive them: reset a scene, receive frames and truth, push,
// get the result; bad messages get reasons and crash nothing.

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <atomic>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "components/common/dds/conversions.h"
#include "components/common/dds/publisher.h"
#include "components/common/dds/subscriber.h"
#include "mqa/msg/ActionResultPubSubTypes.h"
#include "mqa/msg/EpisodeControlPubSubTypes.h"
#include "mqa/msg/GroundTruthPubSubTypes.h"
#include "mqa/msg/JointTrajectoryPubSubTypes.h"
#include "mqa/msg/ObservationPubSubTypes.h"
#include "mqa/msg/PushActionPubSubTypes.h"
#include "mqa/msg/SimStatusPubSubTypes.h"
#include "sensor_msgs/msg/ImagePubSubTypes.h"
#include "tests/cell_client.h"
#include "tests/system_test_helpers.h"

namespace mqa {
namespace {

using systest::Latest;
using systest::Process;

std::string WriteTempFile(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

// Runs a shell command line (bounded by `timeout`, so a wrongly accepted config cannot hang).
CommandResult RunCapture(const std::string& command) {
  CommandResult r;
  FILE* pipe = popen(("timeout 300 " + command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return r;
  char buf[4096];
  size_t n = 0;
  while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) r.output.append(buf, n);
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

std::string Bin(const std::string& name) {
  return std::string(std::getenv("MQA_BIN_DIR")) + "/" + name;
}

// A push through the most visible object of the frame from its left (reachable).
mqa::msg::PushAction PushThroughAVisibleObject(const mqa::msg::GroundTruth& truth) {
  const mqa::msg::ObjectTruth* target = nullptr;
  for (const auto& o : truth.objects()) {
    if (o.bbox().x() < 24 || o.bbox().x() + o.bbox().width() / 2 > 112) continue;
    if (target == nullptr || o.visible_pixels() > target->visible_pixels()) target = &o;
  }
  mqa::msg::PushAction a;
  a.episode_id(truth.episode_id());
  a.step(1);
  if (target == nullptr) return a;
  a.grid_x(static_cast<int>(target->bbox().x() - 6) / 8);
  a.grid_y(static_cast<int>(target->bbox().y() + target->bbox().height() / 2) / 8);
  a.direction(0);
  return a;
}

TEST(SimDriverSystemTest, ResetPushAndBadInputOverDds) {
  setenv("MQA_DOMAIN_ID", "76", 1);
  dds::Participant p(dds::ParticipantOptions::Named("planner-stand-in"));
  Latest<mqa::msg::SimStatus> statuses;
  Latest<mqa::msg::GroundTruth> truths;
  Latest<mqa::msg::ActionResult> results;
  Latest<mqa::msg::Observation> observations;
  std::atomic<int> color_frames{0}, depth_frames{0};
  dds::Subscriber<mqa::msg::SimStatusPubSubType> status_sub(
      p, dds::topics::kSimStatus,
      [&](const mqa::msg::SimStatus& s, const dds::ReceiveInfo&) { statuses.Set(s); });
  dds::Subscriber<mqa::msg::GroundTruthPubSubType> truth_sub(
      p, dds::topics::kGroundTruthObjects,
      [&](const mqa::msg::GroundTruth& g, const dds::ReceiveInfo&) { truths.Set(g); });
  dds::Subscriber<mqa::msg::ActionResultPubSubType> result_sub(
      p, dds::topics::kActionResult,
      [&](const mqa::msg::ActionResult& r, const dds::ReceiveInfo&) { results.Set(r); });
  dds::Subscriber<mqa::msg::ObservationPubSubType> observation_sub(
      p, dds::topics::kObservation,
      [&](const mqa::msg::Observation& o, const dds::ReceiveInfo&) { observations.Set(o); });
  dds::Subscriber<sensor_msgs::msg::ImagePubSubType> color_sub(
      p, dds::topics::kColorImage, [&](const sensor_msgs::msg::Image& i, const dds::ReceiveInfo&) {
        if (i.encoding() == "rgb8" && i.width() == 224) color_frames++;
      });
  dds::Subscriber<sensor_msgs::msg::ImagePubSubType> depth_sub(
      p, dds::topics::kDepthImage, [&](const sensor_msgs::msg::Image& i, const dds::ReceiveInfo&) {
        if (i.encoding() == "32FC1" && i.width() == 224) depth_frames++;
      });
  dds::Publisher<mqa::msg::EpisodeControlPubSubType> control(p, dds::topics::kEpisodeControl);
  dds::Publisher<mqa::msg::PushActionPubSubType> push(p, dds::topics::kPushAction);
  dds::Publisher<mqa::msg::JointTrajectoryPubSubType> trajectory(p, dds::topics::kJointTrajectory);

  Process sim("mqa-sim-node");
  Process driver("mqa-ur-driver-node");
  ASSERT_TRUE(control.WaitForSubscribers(1, 60.0));
  ASSERT_TRUE(push.WaitForSubscribers(1, 60.0));
  ASSERT_TRUE(depth_sub.WaitForPublishers(1, 60.0));

  // A push before any frame exists is rejected with a reason.
  mqa::msg::PushAction early;
  early.action_id(1);
  early.grid_x(14);
  early.grid_y(14);
  push.Publish(early);
  auto early_result =
      results.WaitFor([](const mqa::msg::ActionResult& r) { return r.action_id() == 1; }, 60);
  ASSERT_TRUE(early_result.has_value());
  EXPECT_FALSE(early_result->accepted());
  EXPECT_NE(early_result->reason().find("depth"), std::string::npos) << early_result->reason();

  // Reset: a settled status, truth and both images arrive.
  mqa::msg::EpisodeControl reset;
  reset.episode_id("ep-sys");
  reset.command(mqa::msg::EPISODE_RESET);
  reset.seed(5);
  reset.difficulty(mqa::msg::DIFFICULTY_EASY);
  control.Publish(reset);
  auto settled = statuses.WaitFor(
      [](const mqa::msg::SimStatus& s) {
        return s.episode_id() == "ep-sys" && s.state() == mqa::msg::SIM_SETTLED;
      },
      120);
  ASSERT_TRUE(settled.has_value());
  auto truth =
      truths.WaitFor([](const mqa::msg::GroundTruth& g) { return g.episode_id() == "ep-sys"; }, 30);
  ASSERT_TRUE(truth.has_value());
  EXPECT_GE(truth->objects().size(), 8u);
  // The image topics are best effort: wait on the frames themselves, not on time.
  dds::WaitUntil([&] { return color_frames > 0 && depth_frames > 0; }, 5.0);
  EXPECT_GE(color_frames.load(), 1);
  EXPECT_GE(depth_frames.load(), 1);
  // The settled frame is also an Observation tied to its episode and step.
  auto obs0 = observations.WaitFor(
      [](const mqa::msg::Observation& o) { return o.episode_id() == "ep-sys" && o.step() == 0; },
      30);
  ASSERT_TRUE(obs0.has_value());
  EXPECT_EQ(obs0->depth().encoding(), "32FC1");
  EXPECT_EQ(obs0->color().width(), 224u);
  EXPECT_EQ(truth->instances().encoding(), "16UC1");

  // Out of grid and unknown direction: rejected with reasons, nothing moves.
  mqa::msg::PushAction out;
  out.episode_id("ep-sys");
  out.action_id(2);
  out.grid_x(40);
  out.grid_y(3);
  push.Publish(out);
  mqa::msg::PushAction bad_dir = out;
  bad_dir.action_id(3);
  bad_dir.grid_x(10);
  bad_dir.direction(9);
  push.Publish(bad_dir);
  auto r2 = results.WaitFor([](const mqa::msg::ActionResult& r) { return r.action_id() == 2; }, 30);
  auto r3 = results.WaitFor([](const mqa::msg::ActionResult& r) { return r.action_id() == 3; }, 30);
  ASSERT_TRUE(r2 && r3);
  EXPECT_FALSE(r2->accepted());
  EXPECT_EQ(r2->reject_code(), mqa::msg::REJECT_OUT_OF_GRID) << r2->reason();
  EXPECT_FALSE(r3->accepted());
  EXPECT_FALSE(r3->reason().empty());

  // A real push through the most visible object from its left: accepted, it moves.
  const mqa::msg::ObjectTruth* target = nullptr;
  for (const auto& o : truth->objects()) {
    if (o.bbox().x() < 24 || o.bbox().x() + o.bbox().width() / 2 > 112) continue;
    if (target == nullptr || o.visible_pixels() > target->visible_pixels()) target = &o;
  }
  ASSERT_NE(target, nullptr);
  mqa::msg::PushAction good;
  good.episode_id("ep-sys");
  good.step(1);
  good.action_id(4);
  good.grid_x(static_cast<int>(target->bbox().x() - 6) / 8);
  good.grid_y(static_cast<int>(target->bbox().y() + target->bbox().height() / 2) / 8);
  good.direction(0);
  push.Publish(good);
  auto r4 =
      results.WaitFor([](const mqa::msg::ActionResult& r) { return r.action_id() == 4; }, 120);
  ASSERT_TRUE(r4.has_value());
  EXPECT_TRUE(r4->accepted()) << r4->reason();
  const auto& moved = r4->objects_moved();
  EXPECT_NE(std::find(moved.begin(), moved.end(), target->id()), moved.end());
  auto obs1 = observations.WaitFor(
      [](const mqa::msg::Observation& o) {
        return o.episode_id() == "ep-sys" && o.action_id() == 4;
      },
      30);
  ASSERT_TRUE(obs1.has_value());
  EXPECT_EQ(obs1->step(), 1u);

  // Kill the driver and start a new one: it gets the current frame (transient local) and
  // pushes without a reset; a push for another episode is refused with the reason.
  EXPECT_EQ(driver.Stop(), 0);
  Process driver2("mqa-ur-driver-node");
  ASSERT_TRUE(push.WaitForSubscribers(1, 60.0));
  mqa::msg::PushAction wrong_episode = good;
  wrong_episode.episode_id("ep-other");
  wrong_episode.action_id(5);
  push.Publish(wrong_episode);
  auto r5 = results.WaitFor([](const mqa::msg::ActionResult& r) { return r.action_id() == 5; }, 60);
  ASSERT_TRUE(r5.has_value());
  EXPECT_FALSE(r5->accepted());
  EXPECT_NE(r5->reason().find("episode"), std::string::npos) << r5->reason();
  mqa::msg::PushAction again = good;
  again.step(2);
  again.action_id(6);
  push.Publish(again);
  auto r6 =
      results.WaitFor([](const mqa::msg::ActionResult& r) { return r.action_id() == 6; }, 120);
  ASSERT_TRUE(r6.has_value());
  EXPECT_TRUE(r6->accepted()) << r6->reason();  // the same reachable cell as push 4

  // Bad messages to the sim: unknown difficulty, NaN in a trajectory. Errors, no crash.
  mqa::msg::EpisodeControl bad_reset = reset;
  bad_reset.episode_id("ep-bad");
  bad_reset.difficulty(7);
  control.Publish(bad_reset);
  auto err = statuses.WaitFor(
      [](const mqa::msg::SimStatus& s) {
        return s.episode_id() == "ep-bad" && s.state() == mqa::msg::SIM_ERROR;
      },
      30);
  ASSERT_TRUE(err.has_value());
  EXPECT_NE(err->message().find("difficulty"), std::string::npos) << err->message();
  mqa::msg::JointTrajectory nan;
  nan.episode_id("ep-sys");
  nan.action_id(99);
  nan.joint_names({"shoulder_pan_joint"});
  mqa::msg::JointTrajectoryPoint point;
  point.positions({std::nan("")});
  nan.points({point});
  trajectory.Publish(nan);
  auto nan_err = statuses.WaitFor(
      [](const mqa::msg::SimStatus& s) {
        return s.action_id() == 99 && s.state() == mqa::msg::SIM_ERROR;
      },
      30);
  ASSERT_TRUE(nan_err.has_value());
  EXPECT_TRUE(sim.Alive());
  EXPECT_TRUE(driver2.Alive());

  // SIGTERM: both stop cleanly, and their writers unmatch at once.
  EXPECT_EQ(driver2.Stop(), 0);
  EXPECT_EQ(sim.Stop(), 0);
  EXPECT_TRUE(dds::WaitUntil([&] { return status_sub.matched_publishers() == 0; }, 2.0));
}

// Issue 8: a push is never planned on a stale frame. The test is the sim here (it publishes the
// frames and answers the trajectories), so it decides which frame the driver has: after push
// 11 settled, the frame of step 0 is stale and push 12 is refused once frame_timeout_s passed;
// push 13 is planned as soon as the frame that followed push 11 (action_id 11) arrives.
TEST(SimDriverSystemTest, APushIsNeverPlannedOnAStaleFrame) {
  setenv("MQA_DOMAIN_ID", "165", 1);
  const std::string driver_config =
      WriteTempFile("driver_stale.yaml",
                    "driver:\n  frame_timeout_s: 3\n  sim_timeout_s: 3600\n"
                    "  sim_health_timeout_s: 3600\n");
  dds::Participant p(dds::ParticipantOptions::Named("sim-stand-in"));
  Latest<mqa::msg::JointTrajectory> trajectories;
  Latest<mqa::msg::ActionResult> results;
  dds::Subscriber<mqa::msg::JointTrajectoryPubSubType> trajectory_sub(
      p, dds::topics::kJointTrajectory,
      [&](const mqa::msg::JointTrajectory& t, const dds::ReceiveInfo&) { trajectories.Set(t); });
  dds::Subscriber<mqa::msg::ActionResultPubSubType> result_sub(
      p, dds::topics::kActionResult,
      [&](const mqa::msg::ActionResult& r, const dds::ReceiveInfo&) { results.Set(r); });
  dds::Publisher<mqa::msg::ObservationPubSubType> observation(p, dds::topics::kObservation);
  dds::Publisher<mqa::msg::SimStatusPubSubType> status(p, dds::topics::kSimStatus);
  dds::Publisher<mqa::msg::PushActionPubSubType> push(p, dds::topics::kPushAction);

  // A frame of the empty bin (floor 1 m below the camera) for episode ep-stale.
  const auto frame = [](uint32_t step, uint64_t action_id) {
    mqa::msg::Observation o;
    o.episode_id("ep-stale");
    o.step(step);
    o.action_id(action_id);
    std::vector<float> floor(224 * 224, 1.0f);
    dds::FillImage(224, 224, "32FC1", floor.data(), o.depth());
    return o;
  };
  const auto push_action = [](uint64_t action_id, uint32_t step) {
    mqa::msg::PushAction a;
    a.episode_id("ep-stale");
    a.step(step);
    a.action_id(action_id);
    a.grid_x(14);
    a.grid_y(14);
    a.direction(0);
    return a;
  };
  const auto result_of = [&](uint64_t id, double timeout_s) {
    return results.WaitFor([id](const mqa::msg::ActionResult& r) { return r.action_id() == id; },
                           timeout_s);
  };
  // The sim's part: the trajectory settles, and the status says so (no frame yet).
  const auto settle = [&](uint64_t id, uint32_t step) {
    if (!trajectories.WaitFor(
            [id](const mqa::msg::JointTrajectory& t) { return t.action_id() == id; }, 60)) {
      return false;
    }
    mqa::msg::SimStatus s;
    s.episode_id("ep-stale");
    s.step(step);
    s.action_id(id);
    s.state(mqa::msg::SIM_SETTLED);
    s.message("settled");
    return status.Publish(s);
  };

  observation.Publish(frame(0, 0));
  Process driver("mqa-ur-driver-node", {"--config", driver_config});
  ASSERT_TRUE(push.WaitForSubscribers(1, 60.0));
  ASSERT_TRUE(observation.WaitForSubscribers(1, 60.0));
  ASSERT_TRUE(status.WaitForSubscribers(1, 60.0));

  push.Publish(push_action(11, 1));
  ASSERT_TRUE(settle(11, 1));
  auto r11 = result_of(11, 60);
  ASSERT_TRUE(r11.has_value());
  EXPECT_TRUE(r11->accepted()) << r11->reason();

  // No frame after push 11: the step-0 frame is stale, so push 12 is refused, with no motion.
  push.Publish(push_action(12, 2));
  auto r12 = result_of(12, 60);
  ASSERT_TRUE(r12.has_value());
  EXPECT_FALSE(r12->accepted());
  EXPECT_NE(r12->reason().find("no frame after the last push (action 11)"), std::string::npos)
      << r12->reason();
  EXPECT_NE(r12->reason().find("refusing to plan on a stale frame"), std::string::npos)
      << r12->reason();
  EXPECT_FALSE(trajectories.WaitFor(
      [](const mqa::msg::JointTrajectory& t) { return t.action_id() == 12; }, 0.0));

  // Push 13 waits for the frame of step 1 (the one after push 11) and is planned on it.
  push.Publish(push_action(13, 2));
  observation.Publish(frame(1, 11));
  ASSERT_TRUE(settle(13, 2));
  auto r13 = result_of(13, 60);
  ASSERT_TRUE(r13.has_value());
  EXPECT_TRUE(r13->accepted()) << r13->reason();
  EXPECT_TRUE(driver.Alive());
  EXPECT_EQ(driver.Stop(), 0);
}

// Issue 8: a push in flight when the sim dies was reported only after sim_timeout_s (60 s).
// The driver watches the sim's heartbeat and answers at once; sim_timeout_s is 3600 here, so
// only the heartbeat watch can answer within the wait below.
TEST(SimDriverSystemTest, APushInFlightWhenTheSimDiesIsRejectedNamingTheSim) {
  setenv("MQA_DOMAIN_ID", "161", 1);
  const std::string driver_config = WriteTempFile(
      "driver_sim_dies.yaml", "driver:\n  sim_timeout_s: 3600\n  sim_health_timeout_s: 3\n");
  systest::CellClient cell("planner-stand-in");
  Process sim("mqa-sim-node");
  Process driver("mqa-ur-driver-node", {"--config", driver_config});
  ASSERT_TRUE(cell.control.WaitForSubscribers(1, 60.0));
  ASSERT_TRUE(cell.push.WaitForSubscribers(1, 60.0));
  ASSERT_TRUE(cell.WaitForResultWriter(60.0));
  auto truth = cell.Reset("ep-dies", 5, mqa::msg::DIFFICULTY_EASY);
  ASSERT_TRUE(truth.has_value());
  mqa::msg::PushAction a = PushThroughAVisibleObject(*truth);
  a.action_id(41);
  cell.push.Publish(a);
  // The driver accepted it and the sim is executing it: kill the sim now.
  ASSERT_TRUE(cell.statuses.WaitFor(
      [](const mqa::msg::SimStatus& s) {
        return s.action_id() == 41 && s.state() == mqa::msg::SIM_BUSY;
      },
      60));
  EXPECT_EQ(sim.Stop(SIGKILL), 128 + SIGKILL);
  auto r = cell.results.WaitFor([](const mqa::msg::ActionResult& x) { return x.action_id() == 41; },
                                120);
  ASSERT_TRUE(r.has_value()) << "no answer for the push in flight";
  EXPECT_FALSE(r->accepted());
  EXPECT_EQ(r->reject_code(), mqa::msg::REJECT_EXECUTION_FAILED) << r->reason();
  EXPECT_NE(r->reason().find("the sim went silent while action 41 was in flight"),
            std::string::npos)
      << r->reason();
  EXPECT_NE(r->reason().find("no health from component 'sim'"), std::string::npos) << r->reason();
  EXPECT_EQ(r->reason().find("did not report the motion settled"), std::string::npos)
      << r->reason();
  EXPECT_TRUE(driver.Alive());
  EXPECT_EQ(driver.Stop(), 0);
}

// Issue 8: a restarted sim silently loaded seed 1; now every start says the episode is lost.
TEST(SimDriverSystemTest, ARestartedSimAnnouncesThatItLostTheEpisode) {
  setenv("MQA_DOMAIN_ID", "162", 1);
  dds::Participant p(dds::ParticipantOptions::Named("planner-stand-in"));
  std::atomic<int> phase{0};
  Latest<mqa::msg::SimStatus> statuses[3];
  dds::Subscriber<mqa::msg::SimStatusPubSubType> status_sub(
      p, dds::topics::kSimStatus,
      [&](const mqa::msg::SimStatus& s, const dds::ReceiveInfo&) { statuses[phase].Set(s); });
  dds::Publisher<mqa::msg::EpisodeControlPubSubType> control(p, dds::topics::kEpisodeControl);
  const std::string kNoScene =
      "no scene: the simulator (re)started and any earlier episode is lost; send an "
      "EpisodeControl reset";
  const auto idle_no_scene = [&](const mqa::msg::SimStatus& s) {
    return s.state() == mqa::msg::SIM_IDLE && s.episode_id().empty() && s.message() == kNoScene;
  };
  {
    Process sim("mqa-sim-node");
    ASSERT_TRUE(statuses[0].WaitFor(idle_no_scene, 60)) << "no start-up status";
    ASSERT_TRUE(control.WaitForSubscribers(1, 60.0));
    mqa::msg::EpisodeControl reset;
    reset.episode_id("ep-lost");
    reset.command(mqa::msg::EPISODE_RESET);
    reset.seed(3);
    reset.difficulty(mqa::msg::DIFFICULTY_EASY);
    control.Publish(reset);
    ASSERT_TRUE(statuses[0].WaitFor(
        [](const mqa::msg::SimStatus& s) {
          return s.episode_id() == "ep-lost" && s.state() == mqa::msg::SIM_SETTLED;
        },
        120));
    EXPECT_EQ(sim.Stop(SIGKILL), 128 + SIGKILL);
  }
  phase = 1;
  {
    // Restarted with no initial_reset: it says the episode is gone and holds no scene.
    Process sim("mqa-sim-node");
    auto s = statuses[1].WaitFor([](const mqa::msg::SimStatus&) { return true; }, 60);
    ASSERT_TRUE(s.has_value());
    EXPECT_TRUE(idle_no_scene(*s))
        << int(s->state()) << " '" << s->episode_id() << "' " << s->message();
    EXPECT_EQ(sim.Stop(), 0);
  }
  phase = 2;
  {
    // With initial_reset the scene it loads is announced as what it is.
    const std::string config =
        WriteTempFile("sim_initial.yaml", "sim:\n  initial_reset: {seed: 4, difficulty: hard}\n");
    Process sim("mqa-sim-node", {"--config", config});
    auto settled = statuses[2].WaitFor(
        [](const mqa::msg::SimStatus& s) { return s.state() == mqa::msg::SIM_SETTLED; }, 120);
    ASSERT_TRUE(settled.has_value());
    EXPECT_EQ(settled->episode_id(), "initial");
    EXPECT_EQ(settled->message(),
              "settled: initial scene seed 4 (hard) as episode 'initial' (the simulator "
              "(re)started; any earlier episode is lost)");
    for (const auto& s : statuses[2].All()) {
      EXPECT_NE(s.episode_id(), "ep-lost");
      if (s.state() == mqa::msg::SIM_IDLE) {
        EXPECT_EQ(s.message(),
                  "the simulator (re)started: any earlier episode is lost; loading the initial "
                  "scene seed 4 (hard) as episode 'initial'");
      }
    }
    EXPECT_EQ(sim.Stop(), 0);
  }
}

// Issue 8: an empty config, a directory or a duplicate key started the sim on defaults, and a
// missing catalogue did not name the config line that pointed to it.
TEST(SimDriverSystemTest, TheSimRefusesBadConfigsNamingFileLineAndKey) {
  setenv("MQA_DOMAIN_ID", "163", 1);
  const std::string sim = Bin("mqa-sim-node");
  const std::string empty = WriteTempFile("sim_empty.yaml", "# nothing here\n");
  CommandResult r = RunCapture(sim + " --config " + empty);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(empty + ":1: configuration file is empty"), std::string::npos)
      << r.output;

  const std::string dir = ::testing::TempDir() + "/sim_dir.yaml";
  std::filesystem::create_directories(dir);
  r = RunCapture(sim + " --config " + dir);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(dir + ": is a directory"), std::string::npos) << r.output;

  const std::string dup = WriteTempFile("sim_dup.yaml",
                                        "sim:\n  noise_seed: 1\n  publish_instances: true\n"
                                        "  noise_seed: 2\n");
  r = RunCapture(sim + " --config " + dup);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(dup + ":4: key 'sim.noise_seed': duplicate key (first at line 2)"),
            std::string::npos)
      << r.output;

  const std::string missing = WriteTempFile(
      "sim_missing_catalogue.yaml",
      "dds:\n  health_period_s: 1.0\nsim:\n  catalogue: /nonexistent/catalogue.yaml\n");
  r = RunCapture(sim + " --config " + missing);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(missing +
                          ":4: key 'sim.catalogue': no such file '/nonexistent/catalogue.yaml'"),
            std::string::npos)
      << r.output;
}

// Issue 8: 20 concurrent `mqa push` callers each get an answer (accepted, or rejected busy);
// none is told that no robot driver subscribes while the driver runs. Two causes were found:
// processes started at once took the same ports (each participant now reserves its own id,
// participant.cc), and with SHM and UDP both carrying discovery some callers never matched the
// driver (discovery now goes over UDP only, participant.cc UseUdpForDiscovery).
TEST(SimDriverSystemTest, TwentyConcurrentMqaPushCallersAllGetAnAnswer) {
  setenv("MQA_DOMAIN_ID", "164", 1);
  systest::CellClient client("planner-stand-in");
  Process sim("mqa-sim-node");
  Process driver("mqa-ur-driver-node");
  ASSERT_TRUE(client.control.WaitForSubscribers(1, 60.0));
  ASSERT_TRUE(client.push.WaitForSubscribers(1, 60.0));
  auto truth = client.Reset("ep-many", 5, mqa::msg::DIFFICULTY_EASY);
  ASSERT_TRUE(truth.has_value());
  const mqa::msg::PushAction cell = PushThroughAVisibleObject(*truth);
  const std::string command = Bin("mqa") + " push --episode ep-many --timeout 240 " +
                              std::to_string(cell.grid_x()) + " " + std::to_string(cell.grid_y()) +
                              " 0";
  constexpr int kCallers = 20;
  std::vector<CommandResult> answers(kCallers);
  std::vector<std::thread> callers;
  for (int i = 0; i < kCallers; ++i) {
    callers.emplace_back([&, i] { answers[i] = RunCapture(command); });
  }
  for (auto& t : callers) t.join();
  int accepted = 0;
  for (int i = 0; i < kCallers; ++i) {
    const CommandResult& a = answers[i];
    EXPECT_TRUE(a.exit_code == 0 || a.exit_code == 1) << "caller " << i << ": " << a.output;
    EXPECT_EQ(a.output.find("no robot driver"), std::string::npos) << "caller " << i;
    if (a.exit_code == 0) {
      ++accepted;
      EXPECT_NE(a.output.find(" accepted "), std::string::npos) << "caller " << i << a.output;
    } else if (a.exit_code == 1) {
      EXPECT_NE(a.output.find("REJECTED (robot busy"), std::string::npos)
          << "caller " << i << ": " << a.output;
    }
  }
  EXPECT_GE(accepted, 1);
  EXPECT_TRUE(sim.Alive());
  EXPECT_TRUE(driver.Alive());
}

}  // namespace
}  // namespace mqa
