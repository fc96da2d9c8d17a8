#include "components/cli/typed_echo.h"

#include <stdexcept>

#include "components/cli/wire_format.h"
#include "components/common/dds/subscriber.h"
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

namespace mqa::cli {

namespace {

template <class PubSubT>
class Typed : public AnySubscription {
 public:
  Typed(dds::Participant& p, const dds::TopicInfo& topic, TextCallback cb)
      : sub_(p, topic.name, topic.qos,
             [cb = std::move(cb)](const typename PubSubT::type& m, const dds::ReceiveInfo& info) {
               cb(Format(m), info.source_timestamp_ns);
             }) {}
  int matched_publishers() const override { return sub_.matched_publishers(); }

 private:
  dds::Subscriber<PubSubT> sub_;
};

template <class PubSubT>
std::unique_ptr<AnySubscription> Make(dds::Participant& p, const dds::TopicInfo& t,
                                      TextCallback cb) {
  return std::make_unique<Typed<PubSubT>>(p, t, std::move(cb));
}

}  // namespace

std::unique_ptr<AnySubscription> SubscribeFormatted(dds::Participant& p, const dds::TopicInfo& t,
                                                    TextCallback cb) {
  const std::string_view type = t.type_name;
  if (type == "sensor_msgs::msg::dds_::Image_")
    return Make<sensor_msgs::msg::ImagePubSubType>(p, t, cb);
  if (type == "sensor_msgs::msg::dds_::CameraInfo_")
    return Make<sensor_msgs::msg::CameraInfoPubSubType>(p, t, cb);
  if (type == "sensor_msgs::msg::dds_::JointState_")
    return Make<sensor_msgs::msg::JointStatePubSubType>(p, t, cb);
  if (type == "mqa::msg::dds_::Question_") return Make<mqa::msg::QuestionPubSubType>(p, t, cb);
  if (type == "mqa::msg::dds_::Answer_") return Make<mqa::msg::AnswerPubSubType>(p, t, cb);
  if (type == "mqa::msg::dds_::PushAction_") return Make<mqa::msg::PushActionPubSubType>(p, t, cb);
  if (type == "mqa::msg::dds_::ActionResult_")
    return Make<mqa::msg::ActionResultPubSubType>(p, t, cb);
  if (type == "mqa::msg::dds_::SceneGraph_") return Make<mqa::msg::SceneGraphPubSubType>(p, t, cb);
  if (type == "mqa::msg::dds_::Detections_") return Make<mqa::msg::DetectionsPubSubType>(p, t, cb);
  if (type == "mqa::msg::dds_::EpisodeControl_")
    return Make<mqa::msg::EpisodeControlPubSubType>(p, t, cb);
  if (type == "mqa::msg::dds_::JointTrajectory_")
    return Make<mqa::msg::JointTrajectoryPubSubType>(p, t, cb);
  if (type == "mqa::msg::dds_::ComponentHealth_")
    return Make<mqa::msg::ComponentHealthPubSubType>(p, t, cb);
  if (type == "mqa::msg::dds_::GroundTruth_")
    return Make<mqa::msg::GroundTruthPubSubType>(p, t, cb);
  if (type == "mqa::msg::dds_::SimStatus_") return Make<mqa::msg::SimStatusPubSubType>(p, t, cb);
  throw std::invalid_argument("no formatter for type " + std::string(type));
}

}  // namespace mqa::cli
