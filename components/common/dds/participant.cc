#include "components/common/dds/participant.h"

#include <arpa/inet.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <sys/file.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <memory>
#include <stdexcept>

namespace mqa::dds {

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

Transport ParseTransport(std::string_view text) {
  if (text == "shm+udp" || text.empty()) return Transport::kShmAndUdp;
  if (text == "udp") return Transport::kUdp;
  if (text == "shm") return Transport::kShm;
  throw std::invalid_argument("transport: expected shm+udp, udp or shm, got '" + std::string(text) +
                              "'");
}

// 65500 bytes (Fast DDS's own default). 1400 (below a 1500-byte Ethernet MTU, so every
// RTPS fragment is one IP packet and a reliable reader repairs exactly what a lossy link
// dropped; tests/loss/loss_test.sh sets it) made the six-process system test on one host
// lose its first frame or graph in 2 of 6 runs on 2 loaded cores, and 0 of 5 with 65500,
// so it is opt-in: dds.udp_max_message_size or MQA_DDS_UDP_MAX_MESSAGE_SIZE=1400 for
// deployments over lossy links.
int DefaultUdpMaxMessageSize() { return 65500; }

namespace {
constexpr int kSecuredUdpMaxMessageSize = 8000;

// Fast DDS picks a participant id per process (the first one is 0 in every process) and, when a
// port of that id cannot be opened, moves that one port on, transport by transport. With SHM and
// UDP together, processes that start at the same moment end up announcing ports another process
// holds on the other transport (seen: two `mqa push` processes bound one UDP port, and 5 of 20
// callers started at once never discovered the driver in 90 s): unicast discovery meant for one
// participant reaches another, and it never matches. So every mqa participant on a host reserves
// an id of its own first: an flock'ed file per domain and id (in /dev/shm, which SHM needs
// anyway, else /tmp), released by the kernel when the process ends however it ends. Returns the
// id and sets *fd to the lock to hold, or -1 (none free: Fast DDS picks, as before).
int ReserveParticipantId(int domain_id, int* fd) {
  *fd = -1;
  // Ports: 7400 + 250 domain + 10 + 2 id (metatraffic) and + 11 + 2 id (user), all < 65536.
  const int port_limit = (65535 - (7400 + 250 * domain_id + 11)) / 2;
  const int max_id = std::min(119, port_limit);
  const char* dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
  for (int id = 0; id <= max_id; ++id) {
    const std::string path = std::string(dir) + "/mqa_dds_participant_d" +
                             std::to_string(domain_id) + "_" + std::to_string(id) + ".lock";
    const int f = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (f < 0) continue;
    if (flock(f, LOCK_EX | LOCK_NB) == 0) {
      *fd = f;
      return id;
    }
    close(f);
  }
  return -1;
}
}  // namespace

std::pair<std::string, int> ResolveDiscoveryServer(const std::string& address) {
  const size_t colon = address.rfind(':');
  if (colon == std::string::npos || colon == 0) {
    throw std::invalid_argument("discovery_server: expected HOST:PORT, got '" + address + "'");
  }
  const std::string host = address.substr(0, colon);
  const std::string port_text = address.substr(colon + 1);
  int port = 0;
  size_t used = 0;
  try {
    port = std::stoi(port_text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != port_text.size() || port <= 0 || port > 65535) {
    throw std::invalid_argument(
        "discovery_server: expected HOST:PORT with a port in 1..65535, "
        "got '" +
        address + "'");
  }
  if (rtps::IPLocator::isIPv4(host)) return {host, port};
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* found = nullptr;
  const int rc = getaddrinfo(host.c_str(), nullptr, &hints, &found);
  if (rc != 0 || found == nullptr) {
    throw std::invalid_argument("discovery_server: cannot resolve host '" + host + "' of '" +
                                address + "' to an IPv4 address: " + gai_strerror(rc));
  }
  char text[INET_ADDRSTRLEN] = {};
  const auto* in = reinterpret_cast<const sockaddr_in*>(found->ai_addr);
  inet_ntop(AF_INET, &in->sin_addr, text, sizeof(text));
  freeaddrinfo(found);
  return {text, port};
}

namespace {

std::string EnvOr(const char* name, const std::string& fallback) {
  const char* value = std::getenv(name);
  return value != nullptr && *value != '\0' ? std::string(value) : fallback;
}

// The default server GUID prefix of `fastdds discovery -i 0`.
constexpr const char* kServerZeroGuidPrefix = "44.53.00.5f.45.50.52.4f.53.49.4d.41";

void AddDiscoveryServer(const std::string& address, fdds::DomainParticipantQos& qos) {
  const auto [ip, port] = ResolveDiscoveryServer(address);
  rtps::RemoteServerAttributes server;
  server.ReadguidPrefix(kServerZeroGuidPrefix);
  rtps::Locator_t locator;
  rtps::IPLocator::setIPv4(locator, ip);
  locator.port = static_cast<uint32_t>(port);
  server.metatrafficUnicastLocatorList.push_back(locator);
  auto& discovery = qos.wire_protocol().builtin.discovery_config;
  discovery.discoveryProtocol = rtps::DiscoveryProtocol_t::CLIENT;
  discovery.m_DiscoveryServers.push_back(server);
}

// With SHM and UDP together, discovery goes over UDP only (SPDP to the multicast group, SEDP
// to this participant's own unicast port); user data still goes over SHM on one host. Fast DDS
// 2.9 with both transports announcing metatraffic lost discovery for good when many processes
// started at once: of 20 `mqa push` callers started together, 2-8 never matched the driver's
// reader within 45-240 s in 4 of 5 runs, while UDP alone or SHM alone lost none in 3 runs each
// (the cause inside Fast DDS is not known). With this, 0 of 20 in 5 of 5 runs
// (sim_driver_system_test TwentyConcurrentMqaPushCallersAllGetAnAnswer). The unicast locator
// is 0.0.0.0 (every interface) at the port the participant id gives (ReserveParticipantId).
void UseUdpForDiscovery(int domain_id, int participant_id, fdds::DomainParticipantQos& qos) {
  auto& builtin = qos.wire_protocol().builtin;
  if (!builtin.metatrafficUnicastLocatorList.empty() ||
      !builtin.metatrafficMulticastLocatorList.empty()) {
    return;  // an XML profile chose its own
  }
  const auto& port = qos.wire_protocol().port;
  const uint32_t base = port.portBase + port.domainIDGain * static_cast<uint32_t>(domain_id);
  rtps::Locator_t multicast;
  multicast.kind = LOCATOR_KIND_UDPv4;
  rtps::IPLocator::setIPv4(multicast, 239, 255, 0, 1);
  multicast.port = base + port.offsetd0;
  builtin.metatrafficMulticastLocatorList.push_back(multicast);
  rtps::Locator_t unicast;
  unicast.kind = LOCATOR_KIND_UDPv4;
  rtps::IPLocator::setIPv4(unicast, 0, 0, 0, 0);
  unicast.port =
      base + port.offsetd1 + port.participantIDGain * static_cast<uint32_t>(participant_id);
  builtin.metatrafficUnicastLocatorList.push_back(unicast);
}

int ParseUdpMaxMessageSize(const std::string& text, const std::string& origin) {
  int value = 0;
  size_t used = 0;
  try {
    value = std::stoi(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || value < kMinUdpMaxMessageSize ||
      value > kMaxUdpMaxMessageSize) {
    throw std::invalid_argument(origin + ": expected bytes in [" +
                                std::to_string(kMinUdpMaxMessageSize) + ", " +
                                std::to_string(kMaxUdpMaxMessageSize) + "], got '" + text + "'");
  }
  return value;
}

}  // namespace

Participant::Participant(ParticipantOptions options) : options_(std::move(options)) {
  // Resolve the environment defaults.
  domain_id_ =
      options_.domain_id >= 0 ? options_.domain_id : std::atoi(EnvOr("MQA_DOMAIN_ID", "0").c_str());
  if (domain_id_ < 0 || domain_id_ > 232) {
    throw std::invalid_argument("domain_id: expected 0..232, got " + std::to_string(domain_id_));
  }
  const Transport transport = options_.transport.has_value()
                                  ? *options_.transport
                                  : ParseTransport(EnvOr("MQA_DDS_TRANSPORT", "shm+udp"));
  const std::string server = EnvOr("MQA_DISCOVERY_SERVER", options_.discovery_server);
  const std::string xml =
      options_.profiles_xml.empty() ? EnvOr("MQA_DDS_PROFILES", "") : options_.profiles_xml;
  // Security: the options' files, else the environment's directory. Every file
  // is checked here so a missing one is named (Fast DDS only says "cannot create").
  std::vector<std::pair<std::string, std::string>> security_properties;
  {
    const bool from_options = !options_.security.empty();
    const SecurityOptions security =
        from_options ? options_.security : SecurityOptions::FromEnvironment();
    if (!security.empty()) {
      const std::string origin = from_options ? std::string("participant '") + options_.name + "'"
                                              : "MQA_DDS_SECURITY_DIR=" + security.dir;
      security_properties =
          SecurityProperties(ResolveSecurityFiles(security, options_.name, origin));
      secured_ = true;
    }
  }
  // With DDS Security the authentication handshake (certificate, permissions
  // document, DH keys: ~3-8 KB) goes out as one message Fast DDS cannot
  // fragment, so the secured default is kSecuredUdpMaxMessageSize; frames are
  // still repaired fragment by fragment, 6 IP packets per fragment.
  udp_max_message_size_ =
      options_.udp_max_message_size != 0
          ? ParseUdpMaxMessageSize(std::to_string(options_.udp_max_message_size),
                                   "dds.udp_max_message_size")
          : ParseUdpMaxMessageSize(EnvOr("MQA_DDS_UDP_MAX_MESSAGE_SIZE",
                                         std::to_string(secured_ ? kSecuredUdpMaxMessageSize
                                                                 : DefaultUdpMaxMessageSize())),
                                   "MQA_DDS_UDP_MAX_MESSAGE_SIZE");

  // XML profiles must be loaded before any default QoS is read, or they are
  // silently ignored.
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  if (!xml.empty()) {
    if (factory->load_XML_profiles_file(xml) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("dds: cannot load XML profile file '" + xml +
                               "' (missing or malformed; Fast DDS logged the line above)");
    }
    xml_loaded_ = true;
  }

  // Participant QoS: name, lease, transports, discovery.
  fdds::DomainParticipantQos qos = factory->get_default_participant_qos();
  if (xml_loaded_) {
    fdds::DomainParticipantQos from_xml;
    if (factory->get_participant_qos_from_profile("mqa_participant", from_xml) ==
        ReturnCode_t::RETCODE_OK) {
      qos = from_xml;
    }
  }
  qos.name(options_.name);
  if (qos.wire_protocol().participant_id < 0) {  // an XML mqa_participant may name its own
    participant_id_ = ReserveParticipantId(domain_id_, &participant_id_lock_fd_);
    qos.wire_protocol().participant_id = participant_id_;
  } else {
    participant_id_ = qos.wire_protocol().participant_id;
  }
  qos.wire_protocol().builtin.discovery_config.leaseDuration =
      eprosima::fastrtps::Duration_t(options_.lease_duration_s);
  qos.wire_protocol().builtin.discovery_config.leaseDuration_announcementperiod =
      eprosima::fastrtps::Duration_t(options_.lease_duration_s / 3.0);
  qos.transport().use_builtin_transports = false;
  qos.transport().send_socket_buffer_size = 4 * 1024 * 1024;
  qos.transport().listen_socket_buffer_size = 4 * 1024 * 1024;
  if (transport != Transport::kUdp) {
    auto shm = std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>();
    shm->segment_size(16 * 1024 * 1024);
    shm->max_message_size(16 * 1024 * 1024 / 4);
    qos.transport().user_transports.push_back(shm);
  }
  if (transport != Transport::kShm) {
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    udp->sendBufferSize = 4 * 1024 * 1024;
    udp->receiveBufferSize = 4 * 1024 * 1024;
    udp->maxMessageSize = static_cast<uint32_t>(udp_max_message_size_);
    qos.transport().user_transports.push_back(udp);
  }
  if (!server.empty()) AddDiscoveryServer(server, qos);
  if (transport == Transport::kShmAndUdp && server.empty() && participant_id_ >= 0) {
    UseUdpForDiscovery(domain_id_, participant_id_, qos);
  }
  for (const auto& [name, value] : security_properties) {
    qos.properties().properties().emplace_back(name, value);
  }

  // The participant and one publisher and subscriber for all our endpoints.
  participant_ = factory->create_participant(static_cast<fdds::DomainId_t>(domain_id_), qos,
                                             options_.listener, fdds::StatusMask::none());
  if (participant_ == nullptr) {
    if (participant_id_lock_fd_ >= 0) close(participant_id_lock_fd_);
    throw std::runtime_error(
        "dds: cannot create participant '" + options_.name + "' on domain " +
        std::to_string(domain_id_) +
        (secured_ ? " with DDS Security (Fast DDS logged why above: a certificate not signed by "
                    "the identity CA, a governance or permissions file not signed by the "
                    "permissions CA, or no grant for the certificate's subject)"
                  : ""));
  }
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    participant_->delete_contained_entities();
    factory->delete_participant(participant_);
    if (participant_id_lock_fd_ >= 0) close(participant_id_lock_fd_);
    throw std::runtime_error("dds: cannot create publisher/subscriber");
  }
}

Participant::~Participant() {
  // Deleting the participant sends the "participant dropped" announcement.
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  // Only now may another participant take this id (and its ports).
  if (participant_id_lock_fd_ >= 0) close(participant_id_lock_fd_);
}

fdds::Topic& Participant::FindOrCreateTopic(const std::string& topic_name, fdds::TypeSupport type) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (auto it = topics_.find(topic_name); it != topics_.end()) return *it->second;
  if (participant_->find_type(type.get_type_name()).empty()) {
    if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
      throw std::runtime_error("dds: cannot register type " + type.get_type_name());
    }
  }
  fdds::Topic* topic =
      participant_->create_topic(topic_name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) {
    throw std::runtime_error("dds: cannot create topic " + topic_name + " of type " +
                             type.get_type_name() + " (another type already uses this name?)");
  }
  topics_.emplace(topic_name, topic);
  return *topic;
}

fdds::DataWriterQos Participant::CalcWriterQos(QosProfile profile) {
  fdds::DataWriterQos qos = BuiltinWriterQos(profile);
  if (xml_loaded_) publisher_->get_datawriter_qos_from_profile(XmlProfileName(profile), qos);
  return qos;
}

fdds::DataReaderQos Participant::CalcReaderQos(QosProfile profile) {
  fdds::DataReaderQos qos = BuiltinReaderQos(profile);
  if (xml_loaded_) subscriber_->get_datareader_qos_from_profile(XmlProfileName(profile), qos);
  return qos;
}

}  // namespace mqa::dds
