// A process that loads an edited XML profile file gets the edited QoS. (Its own
// binary: Fast DDS keeps profiles for the life of the process, by name.)

#include <gtest/gtest.h>

#include <fstream>

#include "components/common/dds/publisher.h"
#include "mqa/msg/SceneGraphPubSubTypes.h"

namespace mqa::dds {
namespace {

TEST(XmlProfileTest, EditedProfileChangesQos) {
  // An edited copy changes the command profile's depth.
  const std::string path = ::testing::TempDir() + "/edited_profiles.xml";
  std::ofstream(path) << R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"><profiles>
  <data_writer profile_name="mqa_sensor_data">
    <qos><reliability><kind>RELIABLE</kind></reliability></qos>
    <topic><historyQos><kind>KEEP_LAST</kind><depth>2</depth></historyQos></topic>
  </data_writer>
</profiles></dds>
)";
  ParticipantOptions edited;
  edited.domain_id = 75;
  edited.name = "edited";
  edited.profiles_xml = path;
  Participant p(edited);
  Publisher<mqa::msg::SceneGraphPubSubType> pub(p, "rt/test/sensor", QosProfile::kSensorData);
  EXPECT_EQ(pub.writer().get_qos().history().depth, 2);
  EXPECT_EQ(pub.writer().get_qos().reliability().kind,
            eprosima::fastdds::dds::RELIABLE_RELIABILITY_QOS);
  // Profiles the file does not name keep their built-in QoS.
  Publisher<mqa::msg::SceneGraphPubSubType> state(p, "rt/test/state", QosProfile::kLatestState);
  EXPECT_EQ(state.writer().get_qos().durability().kind,
            eprosima::fastdds::dds::TRANSIENT_LOCAL_DURABILITY_QOS);
}

}  // namespace
}  // namespace mqa::dds
