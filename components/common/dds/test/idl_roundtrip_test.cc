// Every IDL type survives serialise + deserialise through CDR unchanged.

#include <gtest/gtest.h>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "builtin_interfaces/msg/DurationPubSubTypes.h"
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

namespace mqa::dds {
namespace {

template <class PubSubT>
typename PubSubT::type RoundTrip(const typename PubSubT::type& in) {
  PubSubT type;
  auto message = in;
  const uint32_t size = type.getSerializedSizeProvider(&message)();
  eprosima::fastrtps::rtps::SerializedPayload_t payload(size);
  EXPECT_TRUE(type.serialize(&message, &payload));
  typename PubSubT::type out;
  EXPECT_TRUE(type.deserialize(&payload, &out));
  return out;
}

std_msgs::msg::Header MakeHeader() {
  std_msgs::msg::Header h;
  h.stamp().sec(12);
  h.stamp().nanosec(345);
  h.frame_id("camera_color_optical_frame");
  return h;
}

TEST(IdlRoundTripTest, RosTypes) {
  sensor_msgs::msg::Image image;
  image.header(MakeHeader());
  std::vector<float> depth(224 * 224, 0.95f);
  FillImage(224, 224, "32FC1", depth.data(), image);
  EXPECT_EQ(RoundTrip<sensor_msgs::msg::ImagePubSubType>(image), image);

  sensor_msgs::msg::CameraInfo info;
  info.header(MakeHeader());
  info.width(224);
  info.height(224);
  info.distortion_model("plumb_bob");
  info.d({0, 0, 0, 0, 0});
  info.k({373.3, 0, 111.5, 0, 373.3, 111.5, 0, 0, 1});
  info.roi().do_rectify(true);
  EXPECT_EQ(RoundTrip<sensor_msgs::msg::CameraInfoPubSubType>(info), info);

  sensor_msgs::msg::JointState joints;
  joints.header(MakeHeader());
  joints.name({"shoulder_pan_joint", "elbow_joint"});
  joints.position({0.1, -1.2});
  joints.velocity({0.0, 0.5});
  EXPECT_EQ(RoundTrip<sensor_msgs::msg::JointStatePubSubType>(joints), joints);

  builtin_interfaces::msg::Duration d;
  d.sec(3);
  d.nanosec(7);
  EXPECT_EQ(RoundTrip<builtin_interfaces::msg::DurationPubSubType>(d), d);
}

TEST(IdlRoundTripTest, QuestionAnswerAction) {
  mqa::msg::Question q;
  q.episode_id("ep-1");
  q.question_id("q-7");
  q.text("How many pens are in the bin?");
  q.max_steps(5);
  EXPECT_EQ(RoundTrip<mqa::msg::QuestionPubSubType>(q), q);

  mqa::msg::Answer a;
  a.question_id("q-7");
  a.status(mqa::msg::ANSWER_STATUS_ERROR);
  a.error_message("empty question");
  a.question_type("COUNT");
  a.answer_text("3");
  a.steps_used(2);
  a.evidence_object_ids({4, 9, 11});
  a.program("EXIST(cup)");
  a.graph_step(4);
  a.note("the cup was seen at step 2");
  a.exist_checked(true);
  a.exist_by_bfs(false);
  a.exist_by_lookup(true);
  a.key_node_id(5);
  EXPECT_EQ(RoundTrip<mqa::msg::AnswerPubSubType>(a), a);

  mqa::msg::PushAction p;
  p.episode_id("ep-1");
  p.step(3);
  p.action_id(99);
  p.grid_x(-1);
  p.grid_y(27);
  p.direction(7);
  p.stop(true);
  EXPECT_EQ(RoundTrip<mqa::msg::PushActionPubSubType>(p), p);

  mqa::msg::ActionResult r;
  r.action_id(99);
  r.accepted(false);
  r.reject_code(mqa::msg::REJECT_OUT_OF_GRID);
  r.reason("grid_x -1 outside 0..27");
  r.objects_moved({1, 2});
  EXPECT_EQ(RoundTrip<mqa::msg::ActionResultPubSubType>(r), r);

  mqa::msg::EpisodeControl c;
  c.episode_id("ep-2");
  c.command(mqa::msg::EPISODE_RESET);
  c.seed(0xfeedbeefcafeULL);
  c.difficulty(mqa::msg::DIFFICULTY_HARD);
  EXPECT_EQ(RoundTrip<mqa::msg::EpisodeControlPubSubType>(c), c);
}

TEST(IdlRoundTripTest, GraphDetectionsTruth) {
  mqa::msg::SceneGraph g;
  g.episode_id("ep-1");
  g.step(2);
  g.stamp().sec(5);
  mqa::msg::SceneNode n;
  n.id(3);
  n.category("notebook");
  n.score(0.9f);
  n.bbox().x(10);
  n.bbox().width(40);
  n.visible_fraction(0.6f);
  n.p_WO().z(0.03);
  g.nodes({n, n});
  mqa::msg::SceneEdge e;
  e.src(3);
  e.dst(4);
  e.relation(mqa::msg::RELATION_ABOVE);
  g.edges({e});
  EXPECT_EQ(RoundTrip<mqa::msg::SceneGraphPubSubType>(g), g);

  mqa::msg::Detections dets;
  dets.header(MakeHeader());
  mqa::msg::Detection det;
  det.id(1);
  det.category("key");
  det.mask_rle({1, 2, 3});
  dets.detections({det});
  EXPECT_EQ(RoundTrip<mqa::msg::DetectionsPubSubType>(dets), dets);

  mqa::msg::GroundTruth gt;
  gt.header(MakeHeader());
  mqa::msg::ObjectTruth o;
  o.id(5);
  o.category("pen");
  o.q_WO().w(1.0);
  o.visible_pixels(10);
  o.alone_pixels(40);
  o.occluders({2, 8});
  gt.objects({o});
  mqa::msg::RelationTruth rel;
  rel.src(5);
  rel.dst(2);
  rel.relation(mqa::msg::RELATION_BELOW);
  gt.relations({rel});
  EXPECT_EQ(RoundTrip<mqa::msg::GroundTruthPubSubType>(gt), gt);
}

TEST(IdlRoundTripTest, TrajectoryHealthStatus) {
  mqa::msg::JointTrajectory t;
  t.header(MakeHeader());
  t.action_id(4);
  t.joint_names({"a", "b"});
  mqa::msg::JointTrajectoryPoint pt;
  pt.positions({0.1, 0.2});
  pt.time_from_start().sec(1);
  t.points({pt, pt});
  EXPECT_EQ(RoundTrip<mqa::msg::JointTrajectoryPubSubType>(t), t);

  mqa::msg::ComponentHealth h;
  h.component_name("sim");
  h.host("host-a");
  h.pid(1234);
  h.state(mqa::msg::HEALTH_DEGRADED);
  h.uptime_s(1.5);
  h.errors(2);
  EXPECT_EQ(RoundTrip<mqa::msg::ComponentHealthPubSubType>(h), h);

  mqa::msg::SimStatus s;
  s.state(mqa::msg::SIM_SETTLED);
  s.settle_time_s(0.4);
  s.objects_moved({3});
  s.message("ok");
  EXPECT_EQ(RoundTrip<mqa::msg::SimStatusPubSubType>(s), s);
}

TEST(ConversionsTest, ImageValidation) {
  sensor_msgs::msg::Image image;
  FillImage(4, 2, "rgb8", nullptr, image);
  EXPECT_EQ(image.step(), 12u);
  EXPECT_EQ(image.data().size(), 24u);
  EXPECT_NO_THROW(ValidateImage(image));
  image.data().resize(10);
  EXPECT_THROW(ValidateImage(image), std::invalid_argument);
  image.encoding("yuv422");
  EXPECT_THROW(ValidateImage(image), std::invalid_argument);
}

}  // namespace
}  // namespace mqa::dds
