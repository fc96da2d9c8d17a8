// The QA node over DDS against a fake planner and a fake graph store (each a
// Node, so each sends health): a COUNT question answered with the right number
// and evidence; a malformed question answered ERROR at once, even while another
// explores; two questions in flight both answered, one after the other; a full
// queue refused with a reason; a FAILED exploration and a missing planner
// answered ERROR with the reason. Each test has its own DDS domain.

#include "components/qa/qa_node.h"

#include "components/common/config/deploy_path.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <condition_variable>
#include <mutex>
#include <vector>

namespace mqa::qa {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

// This binary's DDS domains (one per test, so ctest -j and leftovers cannot mix): 151..157.
constexpr int kDomain = 151;
constexpr double kWait_s = 20.0;  // generous: conditions, not sleeps, end every wait

template <class T>
class Inbox {
 public:
  void Push(const T& t) {
    std::lock_guard<std::mutex> lock(mutex_);
    items_.push_back(t);
    cv_.notify_all();
  }
  bool WaitFor(size_t n, double timeout_s = kWait_s) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, std::chrono::duration<double>(timeout_s),
                        [&] { return items_.size() >= n; });
  }
  std::vector<T> items() {
    std::lock_guard<std::mutex> lock(mutex_);
    return items_;
  }
  size_t size() {
    std::lock_guard<std::mutex> lock(mutex_);
    return items_.size();
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<T> items_;
};

NodeOptions Component(const std::string& name, int domain) {
  NodeOptions o;
  o.component_name = name;
  o.dds.domain_id = domain;
  o.dds.name = name;
  o.health_period_s = 0.1;
  return o;
}

// Pens 3 (hidden now) and 8 under the book 5; a cup 9 alone.
mqa::msg::SceneGraph Graph(const std::string& episode, uint32_t step) {
  mqa::msg::SceneGraph g;
  g.episode_id(episode);
  g.step(step);
  auto node = [](int id, const std::string& category, bool visible) {
    mqa::msg::SceneNode n;
    n.id(id);
    n.category(category);
    n.seen(true);
    n.visible_now(visible);
    return n;
  };
  g.nodes(
      {node(3, "pen", false), node(5, "book", true), node(8, "pen", true), node(9, "cup", true)});
  auto edge = [](int src, int dst, uint8_t relation) {
    mqa::msg::SceneEdge e;
    e.src(src);
    e.dst(dst);
    e.relation(relation);
    e.source(mqa::msg::EDGE_OBSERVED_NOW);
    return e;
  };
  g.edges({edge(5, 3, mqa::msg::RELATION_ABOVE), edge(3, 5, mqa::msg::RELATION_BELOW),
           edge(5, 8, mqa::msg::RELATION_ABOVE), edge(8, 5, mqa::msg::RELATION_BELOW)});
  return g;
}

// The QA node, a fake planner and graph store, and an asker, on one domain.
class Harness {
 public:
  struct Config {
    bool planner_health = true;
    bool hold = false;  // the planner answers only when Release() is called
    bool fail = false;  // the planner answers FAILED
    int queue_size = 4;
  };

  Harness(int domain, Config config)
      : config_(config),
        planner_(std::make_unique<Node>(
            Component(config.planner_health ? "planner" : "not-the-planner", domain))),
        graph_store_(Component("graph_store", domain)),
        asker_(Component("asker", domain)),
        status_pub_(std::make_unique<dds::Publisher<mqa::msg::ExplorationStatusPubSubType>>(
            planner_->participant(), dds::topics::kExplorationStatus)),
        graph_pub_(graph_store_.participant(), dds::topics::kSceneGraph),
        question_pub_(asker_.participant(), dds::topics::kQuestion) {
    planner_->health().SetState(HealthState::kOk);
    graph_store_.health().SetState(HealthState::kOk);
    request_sub_ = std::make_unique<dds::Subscriber<mqa::msg::ExplorationRequestPubSubType>>(
        planner_->participant(), dds::topics::kExplorationRequest,
        [this](const mqa::msg::ExplorationRequest& r, const dds::ReceiveInfo&) {
          requests.Push(r);
          if (!config_.hold) Reply(r);
        });
    answer_sub_ = std::make_unique<dds::Subscriber<mqa::msg::AnswerPubSubType>>(
        asker_.participant(), dds::topics::kAnswer,
        [this](const mqa::msg::Answer& a, const dds::ReceiveInfo&) { answers.Push(a); });
    graph_pub_.Publish(Graph("ep-7", 2));

    QaNodeOptions o;
    o.node = Component("qa", domain);
    o.queue_size = config.queue_size;
    o.health_timeout_s = 2.0;
    o.exploration_timeout_s = 60.0;
    o.graph_timeout_s = 10.0;
    qa_ = std::make_unique<QaNode>(o);
    EXPECT_TRUE(question_pub_.WaitForSubscribers(1, kWait_s));
    EXPECT_TRUE(status_pub_->WaitForSubscribers(1, kWait_s));
    EXPECT_TRUE(answer_sub_->WaitForPublishers(1, kWait_s));
    EXPECT_TRUE(graph_pub_.WaitForSubscribers(1, kWait_s));
  }

  ~Harness() {
    qa_.reset();
    request_sub_.reset();
    answer_sub_.reset();
  }

  void Ask(const std::string& id, const std::string& text, const std::string& episode = "") {
    mqa::msg::Question q;
    q.question_id(id);
    q.episode_id(episode);
    q.text(text);
    q.max_steps(5);
    question_pub_.Publish(q);
  }

  // DONE (or FAILED) at step 2 after 2 pushes.
  void Reply(const mqa::msg::ExplorationRequest& r) {
    mqa::msg::ExplorationStatus s;
    s.episode_id(r.episode_id());
    s.question_id(r.question_id());
    s.step(2);
    s.state(config_.fail ? mqa::msg::EXPLORATION_FAILED : mqa::msg::EXPLORATION_DONE);
    s.reason(config_.fail ? "the driver rejected every push" : "confident");
    s.pushes_used(2);
    status_pub_->Publish(s);
  }

  // The planner process dies: its endpoints and its health go.
  void KillPlanner() {
    request_sub_.reset();
    status_pub_.reset();
    planner_.reset();
  }

  // The answer to question `id`, waiting for it.
  std::optional<mqa::msg::Answer> AnswerTo(const std::string& id) {
    std::optional<mqa::msg::Answer> found;
    dds::WaitUntil(
        [&] {
          for (const mqa::msg::Answer& a : answers.items()) {
            if (a.question_id() == id) found = a;
          }
          return found.has_value();
        },
        kWait_s);
    return found;
  }

  Inbox<mqa::msg::ExplorationRequest> requests;
  Inbox<mqa::msg::Answer> answers;

 private:
  Config config_;
  std::unique_ptr<Node> planner_;
  Node graph_store_, asker_;
  std::unique_ptr<dds::Publisher<mqa::msg::ExplorationStatusPubSubType>> status_pub_;
  dds::Publisher<mqa::msg::SceneGraphPubSubType> graph_pub_;
  dds::Publisher<mqa::msg::QuestionPubSubType> question_pub_;
  std::unique_ptr<dds::Subscriber<mqa::msg::ExplorationRequestPubSubType>> request_sub_;
  std::unique_ptr<dds::Subscriber<mqa::msg::AnswerPubSubType>> answer_sub_;
  std::unique_ptr<QaNode> qa_;
};

TEST(QaNodeTest, CountAnsweredFromTheSceneGraphWithEvidence) {
  Harness h(kDomain + 0, {});
  h.Ask("q1", "How many pens are in the bin?");
  const auto a = h.AnswerTo("q1");
  ASSERT_TRUE(a);
  EXPECT_EQ(a->status(), mqa::msg::ANSWER_STATUS_OK) << a->error_message();
  EXPECT_EQ(a->question_type(), "COUNT");
  EXPECT_EQ(a->answer_text(), "2");
  EXPECT_THAT(a->evidence_object_ids(), ElementsAre(3, 8));
  EXPECT_EQ(a->steps_used(), 2u);
  EXPECT_EQ(a->episode_id(), "ep-7");
  EXPECT_EQ(a->program(), "COUNT(pen)");
  EXPECT_FALSE(a->exist_checked());  // not an EXIST question
  EXPECT_EQ(a->key_node_id(), -1);
  // The planner was asked with the program, the text and the latest graph's episode.
  ASSERT_EQ(h.requests.size(), 1u);
  const mqa::msg::ExplorationRequest r = h.requests.items()[0];
  EXPECT_EQ(r.question_id(), "q1");
  EXPECT_EQ(r.episode_id(), "ep-7");
  EXPECT_EQ(r.program_type(), "COUNT");
  EXPECT_EQ(r.arg_a(), "pen");
  EXPECT_EQ(r.max_steps(), 5u);
  EXPECT_EQ(r.text(), "How many pens are in the bin?");
  // A spatial question on the same graph.
  h.Ask("q2", "Is the book on top of a pen?", "ep-7");
  const auto b = h.AnswerTo("q2");
  ASSERT_TRUE(b);
  EXPECT_EQ(b->question_type(), "SPATIAL_YESNO");
  EXPECT_EQ(b->answer_text(), "yes");
  EXPECT_THAT(b->evidence_object_ids(), ElementsAre(3, 5, 8));
}

TEST(QaNodeTest, MalformedQuestionAnsweredAtOnceWhileAnotherExplores) {
  Harness h(kDomain + 1, {.hold = true});
  h.Ask("slow", "What is under the book?");
  ASSERT_TRUE(h.requests.WaitFor(1));  // exploring, held by the planner
  h.Ask("bad", "Is there a banana in the bin?");
  const auto a = h.AnswerTo("bad");
  ASSERT_TRUE(a);
  EXPECT_EQ(a->status(), mqa::msg::ANSWER_STATUS_ERROR);
  EXPECT_THAT(a->error_message(), HasSubstr("unknown object 'banana'"));
  EXPECT_THAT(a->error_message(), HasSubstr("SPATIAL_WHAT"));
  EXPECT_EQ(h.requests.size(), 1u);  // nothing moved for it
  h.Reply(h.requests.items()[0]);
  const auto slow = h.AnswerTo("slow");
  ASSERT_TRUE(slow);
  EXPECT_EQ(slow->answer_text(), "pen");
}

TEST(QaNodeTest, TwoQuestionsInFlightAreBothAnsweredInTurn) {
  Harness h(kDomain + 2, {.hold = true});
  h.Ask("first", "Is there a cup?");
  h.Ask("second", "How many books are there");
  ASSERT_TRUE(h.requests.WaitFor(1));
  // The second waits in the queue: no request for it while the first explores.
  EXPECT_FALSE(h.requests.WaitFor(2, 0.5));
  h.Reply(h.requests.items()[0]);
  ASSERT_TRUE(h.requests.WaitFor(2));
  EXPECT_EQ(h.requests.items()[1].question_id(), "second");
  h.Reply(h.requests.items()[1]);
  const auto first = h.AnswerTo("first");
  const auto second = h.AnswerTo("second");
  ASSERT_TRUE(first && second);
  EXPECT_EQ(first->answer_text(), "yes");
  EXPECT_EQ(second->answer_text(), "1");
  // The cup 9 has no edge: the paper's search from the key node (the book 5, the most edges)
  // does not reach it, the lookup finds it; the answer is the lookup's and says both.
  EXPECT_TRUE(first->exist_checked());
  EXPECT_FALSE(first->exist_by_bfs());
  EXPECT_TRUE(first->exist_by_lookup());
  EXPECT_EQ(first->key_node_id(), 5);
  EXPECT_EQ(first->graph_step(), 2u);
}

TEST(QaNodeTest, FullQueueRefusedWithAReason) {
  Harness h(kDomain + 3, {.hold = true, .queue_size = 0});
  h.Ask("first", "Is there a cup?");
  ASSERT_TRUE(h.requests.WaitFor(1));
  h.Ask("second", "Is there a pen?");
  const auto second = h.AnswerTo("second");
  ASSERT_TRUE(second);
  EXPECT_EQ(second->status(), mqa::msg::ANSWER_STATUS_ERROR);
  EXPECT_THAT(second->error_message(), HasSubstr("queue full"));
  h.Reply(h.requests.items()[0]);
  ASSERT_TRUE(h.AnswerTo("first"));
}

TEST(QaNodeTest, FailedExplorationAnswersErrorWithTheReason) {
  Harness h(kDomain + 4, {.fail = true});
  h.Ask("q", "Is there a key under the book?");
  const auto a = h.AnswerTo("q");
  ASSERT_TRUE(a);
  EXPECT_EQ(a->status(), mqa::msg::ANSWER_STATUS_ERROR);
  EXPECT_THAT(a->error_message(), HasSubstr("the driver rejected every push"));
}

TEST(QaNodeTest, NoPlannerHealthAnswersErrorNamingThePlanner) {
  Harness h(kDomain + 5, {.planner_health = false});
  h.Ask("q", "How many pens are in the bin?");
  const auto a = h.AnswerTo("q");
  ASSERT_TRUE(a);
  EXPECT_EQ(a->status(), mqa::msg::ANSWER_STATUS_ERROR);
  EXPECT_THAT(a->error_message(), HasSubstr("planner is not running"));
  EXPECT_EQ(h.requests.size(), 0u);
}

TEST(QaNodeTest, PlannerGoneWhileExploringAnswersErrorInsteadOfHanging) {
  Harness h(kDomain + 6, {.hold = true});
  h.Ask("q", "Is there a pen under the book?");
  ASSERT_TRUE(h.requests.WaitFor(1));
  h.KillPlanner();
  const auto a = h.AnswerTo("q");
  ASSERT_TRUE(a);
  EXPECT_EQ(a->status(), mqa::msg::ANSWER_STATUS_ERROR);
  EXPECT_THAT(a->error_message(), HasSubstr("planner is not running"));
}

TEST(QaNodeTest, OptionsAreValidated) {
  ConfigReader good = ConfigReader::Parse(
      "qa:\n  queue_size: 2\n  health_timeout_s: 1.5\n  required_components: [planner]\n",
      "qa.yaml");
  const QaNodeOptions o = QaNodeOptions::Load(good, ComponentArgs{});
  EXPECT_EQ(o.queue_size, 2);
  EXPECT_DOUBLE_EQ(o.health_timeout_s, 1.5);
  EXPECT_THAT(o.required_components, ElementsAre("planner"));
  ConfigReader bad = ConfigReader::Parse("qa:\n  queue_sise: 2\n", "qa.yaml");
  try {
    QaNodeOptions::Load(bad, ComponentArgs{});
    ADD_FAILURE() << "accepted a typo";
  } catch (const ConfigError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("qa.queue_sise"));
  }
  ConfigReader shipped = ConfigReader::LoadFile(DeployPath("qa.yaml"));
  EXPECT_NO_THROW(QaNodeOptions::Load(shipped, ComponentArgs{}));
}

}  // namespace
}  // namespace mqa::qa
