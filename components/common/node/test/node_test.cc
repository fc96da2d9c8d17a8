// A Node publishes its health; destroying it unmatches peers at once; config
// and argument errors name the key.

#include "components/common/node/node.h"

#include <gtest/gtest.h>

#include "components/common/dds/subscriber.h"
#include "components/common/node/component_main.h"

namespace mqa {
namespace {

constexpr int kDomain = 72;

TEST(NodeTest, PublishesHealthAndUnmatchesOnDestruction) {
  dds::ParticipantOptions po;
  po.domain_id = kDomain;
  po.name = "observer";
  dds::Participant observer(po);
  std::atomic<int> samples{0};
  std::string component;
  std::mutex m;
  dds::Subscriber<mqa::msg::ComponentHealthPubSubType> sub(
      observer, dds::topics::kHealth,
      [&](const mqa::msg::ComponentHealth& h, const dds::ReceiveInfo&) {
        std::lock_guard<std::mutex> lock(m);
        component = h.component_name();
        samples++;
      });
  {
    NodeOptions o;
    o.component_name = "test-node";
    o.dds.domain_id = kDomain;
    o.health_period_s = 0.05;
    Node node(o);
    node.health().SetState(HealthState::kOk);
    ASSERT_TRUE(sub.WaitForPublishers(1, 10.0));
    for (int i = 0; i < 400 && samples.load() < 3; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(25));
    }
    EXPECT_GE(samples.load(), 3);
  }
  // The participant is gone: the reader unmatches well before the 5 s lease.
  for (int i = 0; i < 100 && sub.matched_publishers() > 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_EQ(sub.matched_publishers(), 0);
  std::lock_guard<std::mutex> lock(m);
  EXPECT_EQ(component, "test-node");
}

TEST(NodeTest, DdsSectionIsValidated) {
  auto config = ConfigReader::Parse("dds:\n  domain_id: 7\n  transprt: udp\n", "node.yaml");
  auto section = config.Child("dds");
  try {
    NodeOptions::Load(section, "x");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("dds.transprt"), std::string::npos) << e.what();
  }
  auto bad = ConfigReader::Parse("dds:\n  domain_id: 300\n", "node.yaml");
  auto bad_section = bad.Child("dds");
  EXPECT_THROW(NodeOptions::Load(bad_section, "x"), ConfigError);
}

TEST(NodeTest, ComponentArgs) {
  const char* ok[] = {"x", "--config", "a.yaml", "--domain-id", "5"};
  const ComponentArgs a = ParseComponentArgs(5, const_cast<char**>(ok));
  EXPECT_EQ(a.config_path, "a.yaml");
  EXPECT_EQ(a.domain_id, 5);
  const char* bad[] = {"x", "--domain-id", "many"};
  EXPECT_THROW(ParseComponentArgs(3, const_cast<char**>(bad)), std::invalid_argument);
  const char* unknown[] = {"x", "--frobnicate"};
  EXPECT_THROW(ParseComponentArgs(2, const_cast<char**>(unknown)), std::invalid_argument);
  // CLI11: a domain outside 0..232, a missing value and a stray word are refused, naming them.
  const char* range[] = {"x", "--domain-id", "300"};
  try {
    ParseComponentArgs(3, const_cast<char**>(range));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--domain-id"), std::string::npos) << e.what();
  }
  const char* missing[] = {"x", "--config"};
  EXPECT_THROW(ParseComponentArgs(2, const_cast<char**>(missing)), std::invalid_argument);
  const char* stray[] = {"x", "extra.yaml"};
  EXPECT_THROW(ParseComponentArgs(2, const_cast<char**>(stray)), std::invalid_argument);
  const char* help[] = {"/usr/bin/mqa-sim-node", "--help"};
  const ComponentArgs h = ParseComponentArgs(2, const_cast<char**>(help));
  EXPECT_TRUE(h.help);
  EXPECT_NE(h.help_text.find("mqa-sim-node"), std::string::npos) << h.help_text;
  EXPECT_NE(h.help_text.find("--config"), std::string::npos) << h.help_text;
}

}  // namespace
}  // namespace mqa
