#pragma once
// RAII DomainParticipant for one mqa process.
//
// Transports: shared memory (16 MiB segment, enough for a burst of RGB-D frames)
// plus UDPv4 with 4 MiB socket buffers and 64 KB datagrams, so a 30 Hz RGB-D
// stream on one host loses nothing and large samples still cross machines.
// Discovery: multicast (SIMPLE) by default, or a client of a Fast DDS Discovery
// Server ("IP:PORT", started with `fastdds discovery -i 0 -l IP -p PORT`).
//
// Destroying the Participant deletes every contained entity and the participant
// itself, which announces our departure so peers unmatch at once rather than
// after the lease. Publishers and Subscribers must not outlive their Participant.

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <utility>

#include "components/common/dds/qos_profiles.h"
#include "components/common/dds/security.h"

namespace mqa::dds {

enum class Transport { kShmAndUdp, kUdp, kShm };

struct ParticipantOptions {
  // < 0: take env MQA_DOMAIN_ID, else 0.
  int domain_id = -1;
  std::string name = "mqa";
  // XML QoS profile file; "" takes env MQA_DDS_PROFILES, and none at all uses
  // the built-in profiles.
  std::string profiles_xml;
  // Empty: env MQA_DDS_TRANSPORT ("shm+udp" | "udp" | "shm"), else shm+udp.
  std::optional<Transport> transport;
  // "HOST:PORT" of a discovery server (an IPv4 address or a host name, resolved
  // to IPv4 when the participant is made); "" takes env MQA_DISCOVERY_SERVER,
  // else multicast.
  std::string discovery_server;
  // DDS Security (security.h); empty takes env MQA_DDS_SECURITY_DIR (and
  // MQA_DDS_SECURITY_IDENTITY), and none at all runs unsecured.
  SecurityOptions security;
  // Largest UDP datagram (bytes, 1200..65500); 0 takes env
  // MQA_DDS_UDP_MAX_MESSAGE_SIZE, else DefaultUdpMaxMessageSize(). Fast DDS cuts
  // every sample into fragments of the smallest transport's size (SHM included),
  // and a reliable reader repairs a sample fragment by fragment: below the path
  // MTU one lost packet costs one fragment, above it a lost IP fragment loses
  // the whole datagram each time it is resent.
  int udp_max_message_size = 0;
  // How long peers keep us after we vanish without a goodbye (s).
  double lease_duration_s = 5.0;
  // Optional discovery listener (not owned; must outlive the Participant), e.g.
  // for `mqa topic list`.
  eprosima::fastdds::dds::DomainParticipantListener* listener = nullptr;

  // Defaults (environment-driven) with a participant name.
  static ParticipantOptions Named(std::string participant_name) {
    ParticipantOptions o;
    o.name = std::move(participant_name);
    return o;
  }
};

// Parses "shm+udp", "udp", "shm"; throws std::invalid_argument naming the value.
Transport ParseTransport(std::string_view text);

inline constexpr int kMinUdpMaxMessageSize = 1200;
inline constexpr int kMaxUdpMaxMessageSize = 65500;
// The default when neither the option nor the environment sets it (participant.cc).
int DefaultUdpMaxMessageSize();

// "HOST:PORT" -> {IPv4 address, port}: an IPv4 literal as it is, a host name
// resolved (getaddrinfo, IPv4). Throws std::invalid_argument naming
// `discovery_server` and the address (bad form, bad port, unknown host).
std::pair<std::string, int> ResolveDiscoveryServer(const std::string& address);

class Participant {
 public:
  // Throws std::runtime_error when the participant cannot be created or the XML
  // profile file does not load (the message names the file).
  explicit Participant(ParticipantOptions options);
  ~Participant();

  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  int domain_id() const { return domain_id_; }
  const std::string& name() const { return options_.name; }
  bool has_xml_profiles() const { return xml_loaded_; }
  bool secured() const { return secured_; }
  int udp_max_message_size() const { return udp_max_message_size_; }
  // The RTPS participant id this participant reserved on the host (its ports follow from it),
  // -1 when none could be reserved and Fast DDS picked one.
  int participant_id() const { return participant_id_; }

  eprosima::fastdds::dds::DomainParticipant& get() { return *participant_; }
  eprosima::fastdds::dds::Publisher& publisher() { return *publisher_; }
  eprosima::fastdds::dds::Subscriber& subscriber() { return *subscriber_; }

  // Registers the type on first use and returns the (shared) topic. Thread-safe.
  eprosima::fastdds::dds::Topic& FindOrCreateTopic(const std::string& topic_name,
                                                   eprosima::fastdds::dds::TypeSupport type);

  // QoS of a profile: the XML profile of that name when loaded, else built-in.
  eprosima::fastdds::dds::DataWriterQos CalcWriterQos(QosProfile profile);
  eprosima::fastdds::dds::DataReaderQos CalcReaderQos(QosProfile profile);

 private:
  ParticipantOptions options_;
  int domain_id_ = 0;
  bool xml_loaded_ = false;
  bool secured_ = false;
  int udp_max_message_size_ = kMaxUdpMaxMessageSize;
  int participant_id_ = -1;
  int participant_id_lock_fd_ = -1;  // held (flock) while the participant lives
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
};

}  // namespace mqa::dds
