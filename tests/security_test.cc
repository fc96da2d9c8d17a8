// DDS Security end to end: certificates made at test time by
// deploy/security/make_certs.sh into a temporary directory; a secured writer and
// reader exchange commands and an RGB-D-sized latest-state sample, while an
// unsecured participant and one whose certificate comes from a foreign CA
// discover no endpoint and receive nothing. Bad security settings are errors
// naming the key and the file.

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <condition_variable>
#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <filesystem>
#include <mutex>
#include <string>

#include "components/common/config/config.h"
#include "components/common/dds/publisher.h"
#include "components/common/dds/subscriber.h"
#include "components/common/node/node.h"
#include "mqa/msg/BenchSamplePubSubTypes.h"
#include "mqa/msg/QuestionPubSubTypes.h"

namespace mqa::dds {
namespace {

namespace fs = std::filesystem;
namespace fdds = eprosima::fastdds::dds;

constexpr int kDomain = 211;  // this test binary's own DDS domain
constexpr std::string_view kBigTopic = "rt/mqa/test/security_big";
constexpr size_t kRgbdBytes = 224 * 224 * 3 + 224 * 224 * 4;

// Two certificate sets: ours, and a stranger's with its own CA.
class SecurityTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new fs::path(fs::path(::testing::TempDir()) /
                         ("mqa_security_test_" + std::to_string(getpid())));
    fs::remove_all(*root_);
    const std::string script =
        std::string(std::getenv("MQA_SOURCE_DIR")) + "/deploy/security/make_certs.sh";
    for (const char* set : {"ours", "foreign"}) {
      const std::string cmd =
          script + " " + (*root_ / set).string() + " writer reader default >/dev/null";
      ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    }
  }
  static void TearDownTestSuite() {
    fs::remove_all(*root_);
    delete root_;
  }

  static ParticipantOptions Secured(const std::string& name, const char* set = "ours") {
    ParticipantOptions o;
    o.domain_id = kDomain;
    o.name = name;
    o.security.dir = (*root_ / set).string();
    return o;
  }

  static fs::path* root_;
};
fs::path* SecurityTest::root_ = nullptr;

// Counts the remote writers a participant discovers (the intruders only read).
class WriterCounter : public fdds::DomainParticipantListener {
 public:
  void on_publisher_discovery(fdds::DomainParticipant*,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&&) override {
    writers.fetch_add(1);
  }
  std::atomic<int> writers{0};
};

struct Inbox {
  std::mutex m;
  std::condition_variable cv;
  int questions = 0;
  size_t big_bytes = 0;
  bool WaitFor(int n_questions, double timeout_s) {
    std::unique_lock<std::mutex> lock(m);
    return cv.wait_for(lock, std::chrono::duration<double>(timeout_s),
                       [&] { return questions >= n_questions && big_bytes > 0; });
  }
};

// A participant with readers on both test topics.
struct Listening {
  Listening(Participant& p, Inbox& inbox)
      : questions(p, topics::kQuestion,
                  [&inbox](const mqa::msg::Question&, const ReceiveInfo&) {
                    std::lock_guard<std::mutex> lock(inbox.m);
                    ++inbox.questions;
                    inbox.cv.notify_all();
                  }),
        big(p, kBigTopic, QosProfile::kLatestState,
            [&inbox](const mqa::msg::BenchSample& s, const ReceiveInfo&) {
              std::lock_guard<std::mutex> lock(inbox.m);
              inbox.big_bytes = s.payload().size();
              inbox.cv.notify_all();
            }) {}
  Subscriber<mqa::msg::QuestionPubSubType> questions;
  Subscriber<mqa::msg::BenchSamplePubSubType> big;
};

TEST_F(SecurityTest, ASecuredPairTalksAndStrangersSeeNothing) {
  // The strangers come first, so they have every chance to discover the pair.
  WriterCounter plain_seen, foreign_seen;
  ParticipantOptions plain_options;
  plain_options.domain_id = kDomain;
  plain_options.name = "plain";
  plain_options.listener = &plain_seen;
  Participant plain(plain_options);
  ASSERT_FALSE(plain.secured());
  ParticipantOptions foreign_options = Secured("writer", "foreign");  // same name, other CA
  foreign_options.listener = &foreign_seen;
  Participant foreign(foreign_options);
  ASSERT_TRUE(foreign.secured());
  Inbox plain_inbox, foreign_inbox, reader_inbox;
  Listening plain_readers(plain, plain_inbox), foreign_readers(foreign, foreign_inbox);

  // The reader takes its directory from the environment (as `mqa launch` passes it).
  setenv("MQA_DDS_SECURITY_DIR", (*root_ / "ours").c_str(), 1);
  setenv("MQA_DDS_SECURITY_IDENTITY", "reader", 1);
  ParticipantOptions reader_options;
  reader_options.domain_id = kDomain;
  reader_options.name = "secured-reader";
  Participant reader(reader_options);
  unsetenv("MQA_DDS_SECURITY_DIR");
  unsetenv("MQA_DDS_SECURITY_IDENTITY");
  ASSERT_TRUE(reader.secured());
  Listening reader_readers(reader, reader_inbox);

  Participant writer(Secured("writer"));
  ASSERT_TRUE(writer.secured());
  Publisher<mqa::msg::QuestionPubSubType> questions(writer, topics::kQuestion);
  Publisher<mqa::msg::BenchSamplePubSubType> big(writer, kBigTopic, QosProfile::kLatestState);
  ASSERT_TRUE(questions.WaitForSubscribers(1, 60.0));
  ASSERT_TRUE(big.WaitForSubscribers(1, 60.0));
  mqa::msg::BenchSample sample;
  sample.seq(1);
  sample.payload().assign(kRgbdBytes, 0x5a);
  ASSERT_TRUE(big.Publish(sample));
  // One question at a time, each waited for: the command profile keeps the last 10 samples,
  // so a burst of 20 may overwrite some before a slow (secured) reader acknowledges them.
  constexpr int kQuestions = 20;
  for (int i = 0; i < kQuestions; ++i) {
    mqa::msg::Question q;
    q.question_id("q" + std::to_string(i));
    q.text("Is there a key in the bin?");
    ASSERT_TRUE(questions.Publish(q));
    ASSERT_TRUE(reader_inbox.WaitFor(i + 1, 60.0)) << "question " << i;
  }
  EXPECT_EQ(reader_inbox.big_bytes, kRgbdBytes);

  // Only the secured reader matched; the strangers saw no writer and got nothing.
  fdds::PublicationMatchedStatus matched;
  questions.writer().get_publication_matched_status(matched);
  EXPECT_EQ(matched.current_count, 1);
  big.writer().get_publication_matched_status(matched);
  EXPECT_EQ(matched.current_count, 1);
  EXPECT_EQ(plain_seen.writers.load(), 0);
  EXPECT_EQ(foreign_seen.writers.load(), 0);
  std::lock_guard<std::mutex> l1(plain_inbox.m);
  std::lock_guard<std::mutex> l2(foreign_inbox.m);
  EXPECT_EQ(plain_inbox.questions, 0);
  EXPECT_EQ(plain_inbox.big_bytes, 0u);
  EXPECT_EQ(foreign_inbox.questions, 0);
  EXPECT_EQ(foreign_inbox.big_bytes, 0u);
}

TEST_F(SecurityTest, AMissingFileIsNamedWithItsKey) {
  const fs::path partial = *root_ / "partial";
  fs::create_directories(partial);
  for (const char* f : {"identity_ca.cert.pem", "permissions_ca.cert.pem", "permissions.p7s",
                        "default.cert.pem", "default.key.pem"}) {
    fs::copy_file(*root_ / "ours" / f, partial / f, fs::copy_options::overwrite_existing);
  }
  setenv("MQA_DDS_SECURITY_DIR", partial.c_str(), 1);
  ParticipantOptions o;
  o.domain_id = kDomain;
  o.name = "partial";
  try {
    Participant p(o);
    ADD_FAILURE() << "a participant without governance was made";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("MQA_DDS_SECURITY_DIR"), std::string::npos) << what;
    EXPECT_NE(what.find("dds.security.governance"), std::string::npos) << what;
    EXPECT_NE(what.find((partial / "governance.p7s").string()), std::string::npos) << what;
  }
  unsetenv("MQA_DDS_SECURITY_DIR");

  ParticipantOptions files = Secured("writer");
  files.security.private_key = (*root_ / "ours" / "nope.key.pem").string();
  try {
    Participant p(files);
    ADD_FAILURE() << "a participant without its key was made";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("dds.security.private_key"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("nope.key.pem"), std::string::npos) << e.what();
  }
}

TEST_F(SecurityTest, ACertificateFromAnotherCaIsRefusedAtCreation) {
  ParticipantOptions o = Secured("writer");
  o.security.certificate = (*root_ / "foreign" / "writer.cert.pem").string();
  o.security.private_key = (*root_ / "foreign" / "writer.key.pem").string();
  try {
    Participant p(o);
    ADD_FAILURE() << "a participant with a foreign certificate was made";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("DDS Security"), std::string::npos) << e.what();
  }
}

// A component config's dds.security block: read into the participant options, and a
// file that is not there is an error naming the config file, its line and the key.
TEST_F(SecurityTest, TheConfigBlockNamesFileLineAndKey) {
  const std::string ours = (*root_ / "ours").string();
  ConfigReader good = ConfigReader::Parse(
      "dds:\n  security:\n    dir: " + ours + "\n    identity: reader\n", "good.yaml");
  const NodeOptions o = NodeOptions::LoadComponent(good, -1, "sim");
  EXPECT_EQ(o.dds.security.dir, ours);
  EXPECT_EQ(o.dds.security.identity, "reader");

  ConfigReader missing = ConfigReader::Parse(
      "dds:\n  security:\n    dir: " + ours + "\n    private_key: /nope/sim.key.pem\n", "bad.yaml");
  try {
    NodeOptions::LoadComponent(missing, -1, "sim");
    ADD_FAILURE() << "a config naming a missing key file loaded";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml:4: key 'dds.security.private_key'"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("/nope/sim.key.pem"), std::string::npos) << e.what();
  }
  ConfigReader unknown =
      ConfigReader::Parse("dds:\n  security:\n    certs: " + ours + "\n", "unknown.yaml");
  EXPECT_THROW(NodeOptions::LoadComponent(unknown, -1, "sim"), ConfigError);
}

}  // namespace
}  // namespace mqa::dds
