// Two processes on one host: every kind of message crosses, and a 30 Hz RGB-D
// stream (224x224 rgb8 + 32FC1) for 5 s arrives complete.

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <gtest/gtest.h>

#include <cstdlib>
#include <mutex>
#include <set>
#include <string>

#include "components/common/dds/subscriber.h"
#include "tests/test_messages.h"

extern char** environ;

namespace mqa {
namespace {

constexpr const char* kDomain = "73";

class Peer {
 public:
  explicit Peer(std::vector<std::string> args) {
    const std::string exe = std::string(std::getenv("MQA_TEST_BIN_DIR")) + "/dds_peer";
    std::vector<char*> argv{const_cast<char*>(exe.c_str())};
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    EXPECT_EQ(posix_spawn(&pid_, exe.c_str(), nullptr, nullptr, argv.data(), environ), 0);
  }
  ~Peer() {
    if (pid_ > 0) {
      kill(pid_, SIGTERM);
      Wait();
    }
  }
  int Wait() {
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

 private:
  pid_t pid_ = -1;
};

class MultiProcessTest : public ::testing::Test {
 protected:
  void SetUp() override { setenv("MQA_DOMAIN_ID", kDomain, 1); }
};

TEST_F(MultiProcessTest, EveryMessageKindCrosses) {
  dds::Participant p(dds::ParticipantOptions::Named("receiver"));
  std::mutex m;
  std::set<std::string> got;
  auto mark = [&](const std::string& kind) {
    std::lock_guard<std::mutex> lock(m);
    got.insert(kind);
  };
  // Each subscriber compares the sample with the known one before counting it.
#define MQA_EXPECT_TOPIC(Type, topic, make, kind)                                              \
  dds::Subscriber<Type##PubSubType> sub_##kind(p, topic,                                       \
                                               [&](const Type& msg, const dds::ReceiveInfo&) { \
                                                 if (msg == make()) mark(#kind);               \
                                               })
  MQA_EXPECT_TOPIC(sensor_msgs::msg::Image, dds::topics::kColorImage, testmsg::Image, image);
  MQA_EXPECT_TOPIC(sensor_msgs::msg::CameraInfo, dds::topics::kColorCameraInfo, testmsg::CameraInfo,
                   camera_info);
  MQA_EXPECT_TOPIC(sensor_msgs::msg::JointState, dds::topics::kJointStates, testmsg::JointState,
                   joint_state);
  MQA_EXPECT_TOPIC(mqa::msg::Question, dds::topics::kQuestion, testmsg::Question, question);
  MQA_EXPECT_TOPIC(mqa::msg::Answer, dds::topics::kAnswer, testmsg::Answer, answer);
  MQA_EXPECT_TOPIC(mqa::msg::PushAction, dds::topics::kPushAction, testmsg::PushAction, push);
  MQA_EXPECT_TOPIC(mqa::msg::ActionResult, dds::topics::kActionResult, testmsg::ActionResult,
                   result);
  MQA_EXPECT_TOPIC(mqa::msg::SceneGraph, dds::topics::kSceneGraph, testmsg::SceneGraph, graph);
  MQA_EXPECT_TOPIC(mqa::msg::Detections, dds::topics::kDetections, testmsg::Detections, detections);
  MQA_EXPECT_TOPIC(mqa::msg::EpisodeControl, dds::topics::kEpisodeControl, testmsg::EpisodeControl,
                   control);
  MQA_EXPECT_TOPIC(mqa::msg::JointTrajectory, dds::topics::kJointTrajectory,
                   testmsg::JointTrajectory, trajectory);
  MQA_EXPECT_TOPIC(mqa::msg::ComponentHealth, dds::topics::kHealth, testmsg::ComponentHealth,
                   health);
  MQA_EXPECT_TOPIC(mqa::msg::GroundTruth, dds::topics::kGroundTruthObjects, testmsg::GroundTruth,
                   truth);
  MQA_EXPECT_TOPIC(mqa::msg::SimStatus, dds::topics::kSimStatus, testmsg::SimStatus, status);
#undef MQA_EXPECT_TOPIC
  Peer peer({"all"});
  for (int i = 0; i < 600; ++i) {
    {
      std::lock_guard<std::mutex> lock(m);
      if (got.size() == 14) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  std::lock_guard<std::mutex> lock(m);
  EXPECT_EQ(got.size(), 14u) << "missing kinds; got " << got.size();
}

TEST_F(MultiProcessTest, RgbdStreamAt30HzArrivesComplete) {
  constexpr int kFrames = 150;  // 5 s at 30 Hz
  dds::Participant p(dds::ParticipantOptions::Named("camera-reader"));
  std::mutex m;
  std::set<int> rgb_frames, depth_frames;
  size_t bad = 0;
  auto on = [&](std::set<int>& frames, size_t expected_bytes, const std::string& encoding) {
    return
        [&, expected_bytes, encoding](const sensor_msgs::msg::Image& img, const dds::ReceiveInfo&) {
          std::lock_guard<std::mutex> lock(m);
          if (img.data().size() != expected_bytes || img.encoding() != encoding) {
            ++bad;
            return;
          }
          int index = 0;
          std::memcpy(&index, img.data().data(), sizeof(index));
          frames.insert(index);
        };
  };
  dds::Subscriber<sensor_msgs::msg::ImagePubSubType> rgb(p, dds::topics::kColorImage,
                                                         on(rgb_frames, 224 * 224 * 3, "rgb8"));
  dds::Subscriber<sensor_msgs::msg::ImagePubSubType> depth(
      p, dds::topics::kDepthImage, on(depth_frames, 224 * 224 * 4, "32FC1"));
  Peer peer({"stream", std::to_string(kFrames)});
  EXPECT_EQ(peer.Wait(), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  std::lock_guard<std::mutex> lock(m);
  EXPECT_EQ(bad, 0u);
  EXPECT_EQ(rgb_frames.size(), static_cast<size_t>(kFrames));
  EXPECT_EQ(depth_frames.size(), static_cast<size_t>(kFrames));
}

}  // namespace
}  // namespace mqa
