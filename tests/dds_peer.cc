// A second process for the DDS tests (not part of mqa):
//   dds_peer all      publish one sample of every message type, repeatedly,
//                     until SIGTERM (the test kills it once it has them all)
//   dds_peer stream N publish N RGB + depth frame pairs at 30 Hz on the camera topics
//   dds_peer answer   answer every Question with "peer:<text>" until SIGTERM
// Domain and transport come from MQA_DOMAIN_ID / MQA_DDS_TRANSPORT /
// MQA_DISCOVERY_SERVER like every mqa process.

#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>

#include "components/common/dds/publisher.h"
#include "components/common/dds/subscriber.h"
#include "components/common/node/signals.h"
#include "tests/test_messages.h"

namespace mqa {
namespace {

template <class PubSubT>
void PublishWhenMatched(dds::Publisher<PubSubT>& pub, const typename PubSubT::type& m) {
  if (pub.matched_subscribers() > 0) pub.Publish(m);
}

int All() {
  dds::Participant p(dds::ParticipantOptions::Named("peer-all"));
  dds::Publisher<sensor_msgs::msg::ImagePubSubType> image(p, dds::topics::kColorImage);
  dds::Publisher<sensor_msgs::msg::CameraInfoPubSubType> info(p, dds::topics::kColorCameraInfo);
  dds::Publisher<sensor_msgs::msg::JointStatePubSubType> joints(p, dds::topics::kJointStates);
  dds::Publisher<mqa::msg::QuestionPubSubType> question(p, dds::topics::kQuestion);
  dds::Publisher<mqa::msg::AnswerPubSubType> answer(p, dds::topics::kAnswer);
  dds::Publisher<mqa::msg::PushActionPubSubType> push(p, dds::topics::kPushAction);
  dds::Publisher<mqa::msg::ActionResultPubSubType> result(p, dds::topics::kActionResult);
  dds::Publisher<mqa::msg::SceneGraphPubSubType> graph(p, dds::topics::kSceneGraph);
  dds::Publisher<mqa::msg::DetectionsPubSubType> detections(p, dds::topics::kDetections);
  dds::Publisher<mqa::msg::EpisodeControlPubSubType> control(p, dds::topics::kEpisodeControl);
  dds::Publisher<mqa::msg::JointTrajectoryPubSubType> trajectory(p, dds::topics::kJointTrajectory);
  dds::Publisher<mqa::msg::ComponentHealthPubSubType> health(p, dds::topics::kHealth);
  dds::Publisher<mqa::msg::GroundTruthPubSubType> truth(p, dds::topics::kGroundTruthObjects);
  dds::Publisher<mqa::msg::SimStatusPubSubType> status(p, dds::topics::kSimStatus);
  std::printf("ready\n");
  std::fflush(stdout);
  while (WaitForTerminationSignal(0.05) == 0) {
    PublishWhenMatched(image, testmsg::Image());
    PublishWhenMatched(info, testmsg::CameraInfo());
    PublishWhenMatched(joints, testmsg::JointState());
    PublishWhenMatched(question, testmsg::Question());
    PublishWhenMatched(answer, testmsg::Answer());
    PublishWhenMatched(push, testmsg::PushAction());
    PublishWhenMatched(result, testmsg::ActionResult());
    PublishWhenMatched(graph, testmsg::SceneGraph());
    PublishWhenMatched(detections, testmsg::Detections());
    PublishWhenMatched(control, testmsg::EpisodeControl());
    PublishWhenMatched(trajectory, testmsg::JointTrajectory());
    PublishWhenMatched(health, testmsg::ComponentHealth());
    PublishWhenMatched(truth, testmsg::GroundTruth());
    PublishWhenMatched(status, testmsg::SimStatus());
  }
  return 0;
}

int Stream(int frames) {
  dds::Participant p(dds::ParticipantOptions::Named("peer-stream"));
  dds::Publisher<sensor_msgs::msg::ImagePubSubType> rgb(p, dds::topics::kColorImage);
  dds::Publisher<sensor_msgs::msg::ImagePubSubType> depth(p, dds::topics::kDepthImage);
  if (!rgb.WaitForSubscribers(1, 30.0) || !depth.WaitForSubscribers(1, 30.0)) {
    std::fprintf(stderr, "dds_peer: no subscriber\n");
    return 1;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  sensor_msgs::msg::Image color = testmsg::Image();
  sensor_msgs::msg::Image metric = testmsg::DepthImage();
  auto next = std::chrono::steady_clock::now();
  for (int i = 0; i < frames; ++i) {
    std::this_thread::sleep_until(next);
    next += std::chrono::microseconds(33333);
    // The frame index rides in the first four bytes of each image.
    std::memcpy(color.data().data(), &i, sizeof(i));
    std::memcpy(metric.data().data(), &i, sizeof(i));
    if (!rgb.Publish(color) || !depth.Publish(metric)) return 1;
  }
  std::this_thread::sleep_for(std::chrono::seconds(1));
  return 0;
}

int Answer() {
  dds::Participant p(dds::ParticipantOptions::Named("peer-answer"));
  dds::Publisher<mqa::msg::AnswerPubSubType> answers(p, dds::topics::kAnswer);
  dds::Subscriber<mqa::msg::QuestionPubSubType> questions(
      p, dds::topics::kQuestion, [&](const mqa::msg::Question& q, const dds::ReceiveInfo&) {
        mqa::msg::Answer a;
        a.question_id(q.question_id());
        a.episode_id(q.episode_id());
        a.status(mqa::msg::ANSWER_STATUS_OK);
        a.question_type("ECHO");
        a.answer_text("peer:" + q.text());
        answers.Publish(a);
      });
  std::printf("ready\n");
  std::fflush(stdout);
  WaitForTerminationSignal();
  return 0;
}

}  // namespace
}  // namespace mqa

int main(int argc, char** argv) {
  mqa::BlockTerminationSignals();
  const std::string mode = argc > 1 ? argv[1] : "";
  try {
    if (mode == "all") return mqa::All();
    if (mode == "stream") return mqa::Stream(argc > 2 ? std::atoi(argv[2]) : 150);
    if (mode == "answer") return mqa::Answer();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dds_peer: %s\n", e.what());
    return 1;
  }
  std::fprintf(stderr, "usage: dds_peer all|stream N|answer\n");
  return 2;
}
