// MQA_DISCOVERY_SERVER / dds.discovery_server takes a host name: it is resolved
// to IPv4 when the participant is made, and two clients of a real Fast DDS
// discovery server named "localhost:PORT" find each other through it (clients
// do no multicast discovery, so only the server can have joined them).

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <condition_variable>
#include <mutex>
#include <string>

#include "components/common/dds/publisher.h"
#include "components/common/dds/subscriber.h"
#include "mqa/msg/QuestionPubSubTypes.h"

extern char** environ;

namespace mqa::dds {
namespace {

constexpr int kDomain = 212;  // this test binary's own DDS domain
constexpr int kServerPort = 11842;

std::string ErrorOf(const std::string& address) {
  try {
    ResolveDiscoveryServer(address);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(DiscoveryServerTest, HostNamesResolveToIpv4AndLiteralsStay) {
  EXPECT_EQ(ResolveDiscoveryServer("localhost:11811"),
            std::make_pair(std::string("127.0.0.1"), 11811));
  EXPECT_EQ(ResolveDiscoveryServer("10.0.0.1:7400"), std::make_pair(std::string("10.0.0.1"), 7400));
  const std::string unknown = ErrorOf("no-such-host.invalid:11811");
  EXPECT_NE(unknown.find("discovery_server"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("no-such-host.invalid"), std::string::npos) << unknown;
  for (const char* bad :
       {"localhost", "localhost:", "localhost:0", "localhost:70000", "localhost:12x", ":11811"}) {
    const std::string e = ErrorOf(bad);
    EXPECT_NE(e.find("discovery_server"), std::string::npos) << bad << ": " << e;
  }
}

TEST(DiscoveryServerTest, TwoClientsOfANamedServerExchangeData) {
  const std::string port = std::to_string(kServerPort);
  const char* argv[] = {
      "fast-discovery-server", "-i", "0", "-l", "127.0.0.1", "-p", port.c_str(), nullptr};
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  pid_t server = -1;
  ASSERT_EQ(posix_spawnp(&server, "fast-discovery-server", &actions, nullptr,
                         const_cast<char* const*>(argv), environ),
            0)
      << "fast-discovery-server (Debian fastdds-tools) not on PATH";
  posix_spawn_file_actions_destroy(&actions);
  {
    ParticipantOptions o;
    o.domain_id = kDomain;
    o.transport = Transport::kUdp;
    o.discovery_server = "localhost:" + port;
    o.name = "client-a";
    Participant a(o);
    o.name = "client-b";
    Participant b(o);
    std::mutex m;
    std::condition_variable cv;
    std::string got;
    Subscriber<mqa::msg::QuestionPubSubType> sub(
        b, topics::kQuestion, [&](const mqa::msg::Question& q, const ReceiveInfo&) {
          std::lock_guard<std::mutex> lock(m);
          got = q.text();
          cv.notify_all();
        });
    Publisher<mqa::msg::QuestionPubSubType> pub(a, topics::kQuestion);
    EXPECT_TRUE(pub.WaitForSubscribers(1, 30.0));
    mqa::msg::Question q;
    q.question_id("q1");
    q.text("through the server");
    EXPECT_TRUE(pub.Publish(q));
    std::unique_lock<std::mutex> lock(m);
    EXPECT_TRUE(cv.wait_for(lock, std::chrono::seconds(30), [&] { return !got.empty(); }));
    EXPECT_EQ(got, "through the server");
  }
  // fast-discovery-server ignores SIGTERM; SIGINT stops it.
  kill(server, SIGINT);
  int status = 0;
  waitpid(server, &status, 0);
}

}  // namespace
}  // namespace mqa::dds
