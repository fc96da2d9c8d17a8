#pragma once
// Named QoS profiles, defined once (here) and overridable by an XML profile file.
//
//   kSensorData   best effort, keep last 5, volatile     (images, joint states, health)
//   kCommand      reliable, keep last 10, volatile       (questions, actions, exploration requests)
//   kLatestState  reliable, keep last 1, transient local (scene graph, camera info, status)
//   kResult       reliable, keep last 32, transient local (action results, answers and
//                 exploration statuses: a caller whose reader matched after its result was
//                 written still gets it by action or question id; discovery is not
//                 symmetric, so the writer of a fast reply, such as an error answer, may
//                 match the caller's reader only after the reply was written)
//
// Reliable writers send heartbeats every kHeartbeatPeriodS, so a lost fragment
// is repaired within ~0.1 s on a lossy link.
//
// Every writer and reader also gets an automatic liveliness lease, so a peer
// that dies without saying goodbye is noticed after kLivelinessLeaseS.
//
// XML override: when an XML file is loaded (ParticipantOptions::profiles_xml or
// env MQA_DDS_PROFILES), a data_writer / data_reader profile named
// "mqa_sensor_data", "mqa_command", "mqa_latest_state" or "mqa_result" replaces the built-in
// QoS of that profile. See deploy/dds/profiles.xml.

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <string_view>

#include "components/common/dds/topics.h"

namespace mqa::dds {

inline constexpr double kLivelinessLeaseS = 3.0;
// Heartbeat period of the reliable (command, latest_state, result) writers.
inline constexpr double kHeartbeatPeriodS = 0.1;
// History of the result profile: the results of this many latest actions are kept for
// readers that match late (20 concurrent callers fit).
inline constexpr int kResultHistoryDepth = 32;

// "sensor_data", "command", "latest_state", "result".
std::string_view ProfileName(QosProfile profile);
// The XML profile name, e.g. "mqa_sensor_data".
std::string XmlProfileName(QosProfile profile);
// Throws std::invalid_argument naming the value for an unknown name.
QosProfile ParseProfile(std::string_view name);

eprosima::fastdds::dds::DataWriterQos BuiltinWriterQos(QosProfile profile);
eprosima::fastdds::dds::DataReaderQos BuiltinReaderQos(QosProfile profile);

}  // namespace mqa::dds
