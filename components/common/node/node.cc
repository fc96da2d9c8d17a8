#include "components/common/node/node.h"

#include "components/common/dds/conversions.h"

namespace mqa {

NodeOptions NodeOptions::Load(ConfigReader& dds_section, const std::string& component_name) {
  NodeOptions o;
  o.component_name = component_name;
  o.dds.name = component_name;
  o.dds.domain_id = static_cast<int>(dds_section.GetInt("domain_id", -1, -1, 232));
  if (dds_section.Has("transport")) {
    o.dds.transport =
        dds::ParseTransport(dds_section.GetChoice("transport", {"shm+udp", "udp", "shm"}));
  }
  o.dds.discovery_server = dds_section.GetString("discovery_server", "");
  o.dds.profiles_xml = dds_section.GetString("profiles_xml", "");
  if (dds_section.Has("udp_max_message_size")) {
    o.dds.udp_max_message_size = static_cast<int>(dds_section.GetInt(
        "udp_max_message_size", {}, dds::kMinUdpMaxMessageSize, dds::kMaxUdpMaxMessageSize));
  }
  if (dds_section.Has("security")) {
    // dds.security: dir (+ identity) and/or the six files; every file named is
    // checked here so the error names this file's line and key.
    ConfigReader sec = dds_section.Child("security");
    dds::SecurityOptions& s = o.dds.security;
    s.dir = sec.GetString("dir", "");
    s.identity = sec.GetString("identity", "");
    const std::pair<const char*, std::string*> files[] = {
        {"identity_ca", &s.identity_ca}, {"certificate", &s.certificate},
        {"private_key", &s.private_key}, {"permissions_ca", &s.permissions_ca},
        {"governance", &s.governance},   {"permissions", &s.permissions}};
    for (const auto& [key, value] : files) {
      *value = sec.GetString(key, "");
      if (value->empty()) continue;
      const std::string why = dds::WhyUnreadable(*value);
      if (!why.empty()) sec.Fail(key, "cannot read '" + *value + "': " + why);
    }
    sec.Finish();
    if (s.empty()) sec.Fail("", "empty: set dir, or the six files");
    try {
      dds::ResolveSecurityFiles(s, component_name, sec.source());
    } catch (const std::invalid_argument& e) {
      throw ConfigError(e.what());
    }
  }
  o.dds.lease_duration_s = dds_section.GetDouble("lease_duration_s", 5.0, 0.5, 600.0);
  o.health_period_s = dds_section.GetDouble("health_period_s", 1.0, 0.05, 60.0);
  dds_section.Finish();
  return o;
}

NodeOptions NodeOptions::LoadComponent(ConfigReader& config, int domain_id_override,
                                       const std::string& component_name) {
  ConfigReader dds_section = config.Child("dds");
  NodeOptions o = Load(dds_section, component_name);
  if (domain_id_override >= 0) o.dds.domain_id = domain_id_override;
  return o;
}

mqa::msg::ComponentHealth ToWire(const HealthReport& report) {
  mqa::msg::ComponentHealth h;
  h.stamp(dds::WireNow());
  h.component_name(report.component);
  h.host(report.host);
  h.pid(report.pid);
  h.state(static_cast<uint8_t>(report.state));
  h.message(report.message);
  h.uptime_s(report.uptime_s);
  h.messages_in(report.messages_in);
  h.messages_out(report.messages_out);
  h.errors(report.errors);
  return h;
}

Node::Node(NodeOptions options)
    : options_(std::move(options)),
      health_(options_.component_name),
      participant_(std::make_unique<dds::Participant>(options_.dds)),
      health_pub_(std::make_unique<dds::Publisher<mqa::msg::ComponentHealthPubSubType>>(
          *participant_, dds::topics::kHealth)) {
  health_thread_ = std::thread([this] { HealthLoop(); });
}

Node::~Node() {
  StopHealth();
  health_pub_.reset();
  participant_.reset();
}

void Node::StopHealth() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopping_) return;
    stopping_ = true;
  }
  cv_.notify_all();
  if (health_thread_.joinable()) health_thread_.join();
}

void Node::PublishHealth() { health_pub_->Publish(ToWire(health_.CalcReport())); }

void Node::HealthLoop() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stopping_) {
    lock.unlock();
    PublishHealth();
    lock.lock();
    cv_.wait_for(lock, std::chrono::duration<double>(options_.health_period_s),
                 [this] { return stopping_; });
  }
}

}  // namespace mqa
