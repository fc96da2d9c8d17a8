#include "components/common/dds/qos_profiles.h"

#include <stdexcept>
#include <string>

namespace mqa::dds {

namespace fdds = eprosima::fastdds::dds;

std::string_view ProfileName(QosProfile profile) {
  switch (profile) {
    case QosProfile::kSensorData:
      return "sensor_data";
    case QosProfile::kCommand:
      return "command";
    case QosProfile::kLatestState:
      return "latest_state";
    case QosProfile::kResult:
      return "result";
  }
  return "unknown";
}

std::string XmlProfileName(QosProfile profile) {
  return "mqa_" + std::string(ProfileName(profile));
}

QosProfile ParseProfile(std::string_view name) {
  for (QosProfile p : {QosProfile::kSensorData, QosProfile::kCommand, QosProfile::kLatestState,
                       QosProfile::kResult}) {
    if (name == ProfileName(p) || name == XmlProfileName(p)) return p;
  }
  throw std::invalid_argument("unknown QoS profile '" + std::string(name) +
                              "' (expected sensor_data, command, latest_state or result)");
}

namespace {

// The policies both ends of a profile must agree on.
template <class Qos>
void ApplyProfile(QosProfile profile, Qos& qos) {
  const eprosima::fastrtps::Duration_t lease(kLivelinessLeaseS);
  qos.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
  qos.liveliness().lease_duration = lease;
  qos.liveliness().announcement_period = eprosima::fastrtps::Duration_t(kLivelinessLeaseS / 3.0);
  switch (profile) {
    case QosProfile::kSensorData:
      qos.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
      qos.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
      qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
      qos.history().depth = 5;
      break;
    case QosProfile::kCommand:
      qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
      qos.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
      qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
      qos.history().depth = 10;
      break;
    case QosProfile::kLatestState:
      qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
      qos.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
      qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
      qos.history().depth = 1;
      break;
    case QosProfile::kResult:
      qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
      qos.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
      qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
      qos.history().depth = kResultHistoryDepth;
      break;
  }
}

}  // namespace

fdds::DataWriterQos BuiltinWriterQos(QosProfile profile) {
  fdds::DataWriterQos qos = fdds::DATAWRITER_QOS_DEFAULT;
  ApplyProfile(profile, qos);
  // Synchronous: write() hands the sample to the transport in the caller's
  // thread. Asynchronous publishing added a thread hop of 0.3-4 ms per sample
  // here and, best effort, dropped samples it had not sent before the history
  // (keep last 5) wrapped. The SHM segment and 4 MB UDP buffers take an image.
  qos.publish_mode().kind = fdds::SYNCHRONOUS_PUBLISH_MODE;
  // Our types have strings and sequences (not plain), so data-sharing cannot apply;
  // turning it off explicitly avoids the AUTO probing.
  qos.data_sharing().off();
  if (profile != QosProfile::kSensorData) {
    // Reliable writers announce unacknowledged samples every kHeartbeatPeriodS
    // (Fast DDS's default is 3 s): on a lossy link a reader that lost a fragment
    // of a frame, or the heartbeat that follows it, asks again within this, not
    // 3 s later. Periodic heartbeats go out only while a sample is unacknowledged.
    qos.reliable_writer_qos().times.heartbeatPeriod =
        eprosima::fastrtps::Duration_t(kHeartbeatPeriodS);
  }
  if (profile == QosProfile::kSensorData) {
    qos.endpoint().history_memory_policy =
        eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  }
  return qos;
}

fdds::DataReaderQos BuiltinReaderQos(QosProfile profile) {
  fdds::DataReaderQos qos = fdds::DATAREADER_QOS_DEFAULT;
  ApplyProfile(profile, qos);
  qos.data_sharing().off();
  qos.endpoint().history_memory_policy =
      eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  return qos;
}

}  // namespace mqa::dds
