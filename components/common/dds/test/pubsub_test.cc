// Publisher/Subscriber in one process: each profile delivers, a late joiner gets
// the latest transient-local sample, a throwing handler does not kill the
// reader, and a bad XML profile file is a clear error.

#include <gtest/gtest.h>

#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <vector>

#include "components/common/dds/publisher.h"
#include "components/common/dds/subscriber.h"
#include "mqa/msg/ActionResultPubSubTypes.h"
#include "mqa/msg/AnswerPubSubTypes.h"
#include "mqa/msg/QuestionPubSubTypes.h"
#include "mqa/msg/SceneGraphPubSubTypes.h"

namespace mqa::dds {
namespace {

// Each DDS test binary has its own domain id so ctest -j is safe.
constexpr int kDomain = 71;

ParticipantOptions Options(const std::string& name) {
  ParticipantOptions o;
  o.domain_id = kDomain;
  o.name = name;
  o.transport = Transport::kShmAndUdp;
  return o;
}

template <class T>
class Inbox {
 public:
  void Push(const T& t) {
    std::lock_guard<std::mutex> lock(mutex_);
    items_.push_back(t);
    cv_.notify_all();
  }
  bool WaitFor(size_t n, double timeout_s) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, std::chrono::duration<double>(timeout_s),
                        [&] { return items_.size() >= n; });
  }
  std::vector<T> items() {
    std::lock_guard<std::mutex> lock(mutex_);
    return items_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<T> items_;
};

TEST(PubSubTest, ReliableCommandsArriveInOrder) {
  Participant a(Options("writer")), b(Options("reader"));
  Inbox<mqa::msg::Question> inbox;
  Subscriber<mqa::msg::QuestionPubSubType> sub(
      b, topics::kQuestion,
      [&](const mqa::msg::Question& q, const ReceiveInfo&) { inbox.Push(q); });
  Publisher<mqa::msg::QuestionPubSubType> pub(a, topics::kQuestion);
  ASSERT_TRUE(pub.WaitForSubscribers(1, 10.0));
  for (int i = 0; i < 5; ++i) {
    mqa::msg::Question q;
    q.question_id("q" + std::to_string(i));
    q.text("Is there a key in the bin?");
    ASSERT_TRUE(pub.Publish(q));
  }
  ASSERT_TRUE(inbox.WaitFor(5, 10.0));
  const auto items = inbox.items();
  for (int i = 0; i < 5; ++i) EXPECT_EQ(items[i].question_id(), "q" + std::to_string(i));
}

TEST(PubSubTest, LateJoinerGetsLatestTransientLocalSample) {
  Participant a(Options("graph-store"));
  Publisher<mqa::msg::SceneGraphPubSubType> pub(a, topics::kSceneGraph);
  for (uint32_t step = 0; step < 3; ++step) {
    mqa::msg::SceneGraph g;
    g.episode_id("ep");
    g.step(step);
    ASSERT_TRUE(pub.Publish(g));
  }
  // Joins after all three were written: receives only the last (keep last 1).
  Participant b(Options("late"));
  Inbox<mqa::msg::SceneGraph> inbox;
  Subscriber<mqa::msg::SceneGraphPubSubType> sub(
      b, topics::kSceneGraph,
      [&](const mqa::msg::SceneGraph& g, const ReceiveInfo&) { inbox.Push(g); });
  ASSERT_TRUE(inbox.WaitFor(1, 10.0));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const auto items = inbox.items();
  ASSERT_EQ(items.size(), 1u);
  EXPECT_EQ(items[0].step(), 2u);
}

// Issue 14: a result written before the caller's reader matched (the driver received the push
// before discovering the caller's reader) was lost. Results are kept (result profile): a reader
// that matches afterwards gets every kept result and picks its own by action id.
TEST(PubSubTest, AResultWrittenBeforeItsReaderMatchedStillArrives) {
  Participant driver(Options("driver"));
  Publisher<mqa::msg::ActionResultPubSubType> pub(driver, topics::kActionResult);
  for (uint64_t id = 1; id <= 3; ++id) {
    mqa::msg::ActionResult r;
    r.action_id(id);
    r.accepted(id != 2);
    ASSERT_TRUE(pub.Publish(r));
  }
  Participant caller(Options("caller"));
  Inbox<mqa::msg::ActionResult> inbox;
  Subscriber<mqa::msg::ActionResultPubSubType> sub(
      caller, topics::kActionResult,
      [&](const mqa::msg::ActionResult& r, const ReceiveInfo&) { inbox.Push(r); });
  ASSERT_TRUE(inbox.WaitFor(3, 10.0));
  const auto items = inbox.items();
  for (uint64_t i = 0; i < 3; ++i) EXPECT_EQ(items[i].action_id(), i + 1);
  EXPECT_FALSE(items[1].accepted());
}

// The same holds for answers: an error answer to a malformed question is written at once, and
// across a discovery server the QA service can match the asker's question writer before its
// answer reader (CI saw `mqa ask` time out so). The asker picks its own by question id.
TEST(PubSubTest, AnAnswerWrittenBeforeItsAskerMatchedStillArrives) {
  Participant qa(Options("qa"));
  Publisher<mqa::msg::AnswerPubSubType> pub(qa, topics::kAnswer);
  for (const char* id : {"q-1", "q-2"}) {
    mqa::msg::Answer a;
    a.question_id(id);
    ASSERT_TRUE(pub.Publish(a));
  }
  Participant asker(Options("asker"));
  Inbox<mqa::msg::Answer> inbox;
  Subscriber<mqa::msg::AnswerPubSubType> sub(
      asker, topics::kAnswer,
      [&](const mqa::msg::Answer& a, const ReceiveInfo&) { inbox.Push(a); });
  ASSERT_TRUE(inbox.WaitFor(2, 10.0));
  EXPECT_EQ(inbox.items()[1].question_id(), "q-2");
}

TEST(PubSubTest, ThrowingHandlerIsContained) {
  Participant a(Options("w")), b(Options("r"));
  Inbox<mqa::msg::Question> inbox;
  Subscriber<mqa::msg::QuestionPubSubType> sub(
      b, topics::kQuestion, [&](const mqa::msg::Question& q, const ReceiveInfo&) {
        if (q.text().empty()) throw std::invalid_argument("empty question");
        inbox.Push(q);
      });
  Publisher<mqa::msg::QuestionPubSubType> pub(a, topics::kQuestion);
  ASSERT_TRUE(pub.WaitForSubscribers(1, 10.0));
  mqa::msg::Question bad, good;
  good.text("Is there a pen in the bin?");
  ASSERT_TRUE(pub.Publish(bad));
  ASSERT_TRUE(pub.Publish(good));
  ASSERT_TRUE(inbox.WaitFor(1, 10.0));
  EXPECT_EQ(sub.errors(), 1u);
  EXPECT_EQ(inbox.items()[0].text(), good.text());
}

TEST(PubSubTest, UnknownTopicNeedsExplicitProfile) {
  Participant a(Options("w"));
  EXPECT_THROW(Publisher<mqa::msg::QuestionPubSubType>(a, "rt/not/in/table"),
               std::invalid_argument);
  EXPECT_NO_THROW(
      Publisher<mqa::msg::QuestionPubSubType>(a, "rt/test/question", QosProfile::kCommand));
}

TEST(PubSubTest, MalformedXmlProfileIsAnError) {
  const std::string path = ::testing::TempDir() + "/bad_profiles.xml";
  std::ofstream(path) << "<?xml version=\"1.0\"?>\n<profiles><participant profile_name=\"x\">\n";
  ParticipantOptions o = Options("xml");
  o.profiles_xml = path;
  try {
    Participant p(o);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  o.profiles_xml = "/nonexistent/profiles.xml";
  EXPECT_THROW(Participant{o}, std::runtime_error);
}

TEST(PubSubTest, XmlProfileOverridesBuiltinQos) {
  // The shipped file restates the built-in values.
  ParticipantOptions shipped = Options("shipped");
  shipped.profiles_xml = std::string(std::getenv("MQA_SOURCE_DIR")) + "/deploy/dds/profiles.xml";
  {
    Participant p(shipped);
    EXPECT_TRUE(p.has_xml_profiles());
    Publisher<mqa::msg::QuestionPubSubType> pub(p, topics::kQuestion);
    EXPECT_EQ(pub.writer().get_qos().history().depth, 10);
    EXPECT_EQ(pub.writer().get_qos().reliability().kind,
              eprosima::fastdds::dds::RELIABLE_RELIABILITY_QOS);
    Publisher<mqa::msg::ActionResultPubSubType> results(p, topics::kActionResult);
    EXPECT_EQ(results.writer().get_qos().history().depth, kResultHistoryDepth);
    EXPECT_EQ(results.writer().get_qos().durability().kind,
              eprosima::fastdds::dds::TRANSIENT_LOCAL_DURABILITY_QOS);
  }
}

TEST(PubSubTest, BadOptionsNameTheField) {
  ParticipantOptions o = Options("x");
  o.domain_id = 500;
  EXPECT_THROW(Participant{o}, std::invalid_argument);
  o.domain_id = kDomain;
  o.discovery_server = "not-an-address";
  try {
    Participant p(o);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("discovery_server"), std::string::npos);
  }
  EXPECT_THROW(ParseTransport("tcp"), std::invalid_argument);
}

}  // namespace
}  // namespace mqa::dds
