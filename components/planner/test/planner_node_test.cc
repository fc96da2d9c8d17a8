// The planner node over DDS against a scripted driver and graph store: it pushes the
// occluder of a hidden target and ends DONE when the next graph shows the target; with
// max_steps 0 it ends DONE at once; a bad program and a silent driver end FAILED with the
// reason (a required component is given health_timeout_s from start-up to be heard). Its own
// DDS domain.

#include "components/planner/planner_node.h"

#include <gtest/gtest.h>

#include <atomic>
#include <condition_variable>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "components/common/dds/conversions.h"
#include "components/common/dds/scene_graph_wire.h"
#include "components/planner/learned/planner_model.h"
#include "mqa/msg/ObservationPubSubTypes.h"

namespace mqa::planner {
namespace {

// A key mostly under a book; `seen` makes the key visible.
graph::SceneGraph KeyUnderBook(const std::string& episode, int step, bool key_seen) {
  graph::SceneGraph g;
  g.episode_id = episode;
  g.step = step;
  graph::Node key;
  key.id = 1;
  key.category = "key";
  key.bbox = {100, 100, 20, 10};
  key.visible_fraction = key.max_visible_fraction = key_seen ? 0.9 : 0.2;
  key.seen = key_seen;
  key.visible_now = true;
  graph::Node book = key;
  book.id = 2;
  book.category = "book";
  book.bbox = {90, 90, 50, 40};
  book.visible_fraction = book.max_visible_fraction = 1.0;
  book.seen = true;
  g.nodes = {key, book};
  if (!key_seen) {
    g.edges.push_back({2, 1, graph::Relation::kAbove, step, graph::EdgeSource::kObservedNow});
    g.edges.push_back({1, 2, graph::Relation::kBelow, step, graph::EdgeSource::kObservedNow});
  }
  return g;
}

// Scripted peers on the planner's topics.
class Harness {
 public:
  explicit Harness(bool driver_alive)
      : driver_alive_(driver_alive),
        participant_(dds::ParticipantOptions::Named("planner-test")),
        request_pub_(participant_, dds::topics::kExplorationRequest),
        graph_pub_(participant_, dds::topics::kSceneGraph),
        result_pub_(participant_, dds::topics::kActionResult),
        health_pub_(participant_, dds::topics::kHealth),
        observation_pub_(participant_, dds::topics::kObservation),
        status_sub_(participant_, dds::topics::kExplorationStatus,
                    [this](const mqa::msg::ExplorationStatus& s, const dds::ReceiveInfo&) {
                      std::lock_guard<std::mutex> lock(mutex_);
                      statuses_.push_back(s);
                      cv_.notify_all();
                    }),
        push_sub_(participant_, dds::topics::kPushAction,
                  [this](const mqa::msg::PushAction& a, const dds::ReceiveInfo&) {
                    // The driver accepts; the graph store then shows the key uncovered.
                    // A dead driver answers nothing.
                    ++pushes_;
                    if (!driver_alive_) return;
                    mqa::msg::ActionResult r;
                    r.episode_id(a.episode_id());
                    r.step(a.step());
                    r.action_id(a.action_id());
                    r.accepted(true);
                    result_pub_.Publish(r);
                    PublishObservation(a.episode_id(), static_cast<int>(a.step()));
                    graph_pub_.Publish(dds::ToWire(
                        KeyUnderBook(a.episode_id(), static_cast<int>(a.step()), true)));
                  }) {
    if (driver_alive) {
      heartbeat_ = std::thread([this] {
        while (!stop_) {
          mqa::msg::ComponentHealth h;
          h.component_name("ur_driver");
          h.state(mqa::msg::HEALTH_OK);
          health_pub_.Publish(h);
          std::this_thread::sleep_for(std::chrono::milliseconds(100));
        }
      });
    }
  }
  ~Harness() {
    stop_ = true;
    if (heartbeat_.joinable()) heartbeat_.join();
  }

  void Start(PlannerNode*) {
    EXPECT_TRUE(request_pub_.WaitForSubscribers(1, 30));
    EXPECT_TRUE(graph_pub_.WaitForSubscribers(1, 30));
    EXPECT_TRUE(status_sub_.WaitForPublishers(1, 30));
    EXPECT_TRUE(push_sub_.WaitForPublishers(1, 30));
    PublishObservation("ep", 0);
    graph_pub_.Publish(dds::ToWire(KeyUnderBook("ep", 0, false)));
  }
  // The settled frame of a step (what the learned planner reads): a grey bin, one box.
  void PublishObservation(const std::string& episode, int step) {
    mqa::msg::Observation o;
    o.episode_id(episode);
    o.step(static_cast<uint32_t>(step));
    std::vector<uint8_t> rgb(224 * 224 * 3, 90);
    std::vector<float> depth(224 * 224, 1.0f);
    for (int v = 100; v < 140; ++v)
      for (int u = 80 + 10 * step; u < 130 + 10 * step; ++u) {
        depth[v * 224 + u] = 0.9f;
        rgb[(v * 224 + u) * 3] = 200;
      }
    dds::FillImage(224, 224, "rgb8", rgb.data(), o.color());
    dds::FillImage(224, 224, "32FC1", depth.data(), o.depth());
    observation_pub_.Publish(o);
  }
  void Request(const std::string& question_id, const std::string& type, uint32_t max_steps,
               const std::string& planner = "", const std::string& text = "") {
    mqa::msg::ExplorationRequest r;
    r.episode_id("ep");
    r.question_id(question_id);
    r.program_type(type);
    r.arg_a("key");
    r.max_steps(max_steps);
    r.planner(planner);
    r.text(text);
    request_pub_.Publish(r);
  }
  // The final (DONE or FAILED) status of a question.
  std::optional<mqa::msg::ExplorationStatus> Final(const std::string& question_id) {
    std::unique_lock<std::mutex> lock(mutex_);
    std::optional<mqa::msg::ExplorationStatus> found;
    cv_.wait_for(lock, std::chrono::seconds(60), [&] {
      for (const auto& s : statuses_) {
        if (s.question_id() == question_id && (s.state() == mqa::msg::EXPLORATION_DONE ||
                                               s.state() == mqa::msg::EXPLORATION_FAILED)) {
          found = s;
          return true;
        }
      }
      return false;
    });
    return found;
  }
  int pushes() const { return pushes_; }

 private:
  const bool driver_alive_;
  dds::Participant participant_;
  dds::Publisher<mqa::msg::ExplorationRequestPubSubType> request_pub_;
  dds::Publisher<mqa::msg::SceneGraphPubSubType> graph_pub_;
  dds::Publisher<mqa::msg::ActionResultPubSubType> result_pub_;
  dds::Publisher<mqa::msg::ComponentHealthPubSubType> health_pub_;
  dds::Publisher<mqa::msg::ObservationPubSubType> observation_pub_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<mqa::msg::ExplorationStatus> statuses_;
  std::atomic<int> pushes_{0};
  std::atomic<bool> stop_{false};
  std::thread heartbeat_;
  dds::Subscriber<mqa::msg::ExplorationStatusPubSubType> status_sub_;
  dds::Subscriber<mqa::msg::PushActionPubSubType> push_sub_;
};

PlannerNodeOptions Options() {
  PlannerNodeOptions o;
  o.node.component_name = "planner";
  o.graph_timeout_s = 20;
  o.result_timeout_s = 20;
  o.health_timeout_s = 1.0;
  return o;
}

TEST(PlannerNodeTest, PushesTheOccluderAndEndsDoneWhenTheTargetShows) {
  setenv("MQA_DOMAIN_ID", "171", 1);
  Harness harness(/*driver_alive=*/true);
  PlannerNode node(Options());
  harness.Start(&node);
  harness.Request("q-zero", "EXIST", 0);
  auto zero = harness.Final("q-zero");
  ASSERT_TRUE(zero.has_value());
  EXPECT_EQ(zero->state(), mqa::msg::EXPLORATION_DONE) << zero->reason();
  EXPECT_EQ(zero->pushes_used(), 0u);
  EXPECT_EQ(harness.pushes(), 0);

  harness.Request("q-exist", "EXIST", 3);
  auto done = harness.Final("q-exist");
  ASSERT_TRUE(done.has_value());
  EXPECT_EQ(done->state(), mqa::msg::EXPLORATION_DONE) << done->reason();
  EXPECT_EQ(done->pushes_used(), 1u);
  EXPECT_EQ(done->step(), 1u);
  EXPECT_EQ(harness.pushes(), 1);
  EXPECT_NE(done->reason().find("seen"), std::string::npos) << done->reason();

  harness.Request("q-bad", "EXISTS", 3);
  auto bad = harness.Final("q-bad");
  ASSERT_TRUE(bad.has_value());
  EXPECT_EQ(bad->state(), mqa::msg::EXPLORATION_FAILED);
  EXPECT_NE(bad->reason().find("bad program"), std::string::npos) << bad->reason();
}

TEST(PlannerNodeTest, ASilentDriverEndsTheExplorationFailedNamingIt) {
  setenv("MQA_DOMAIN_ID", "172", 1);
  Harness harness(/*driver_alive=*/false);
  PlannerNode node(Options());
  harness.Start(&node);
  harness.Request("q-nodriver", "EXIST", 3);
  auto failed = harness.Final("q-nodriver");
  ASSERT_TRUE(failed.has_value());
  EXPECT_EQ(failed->state(), mqa::msg::EXPLORATION_FAILED);
  // Before the push ("is not running") or while it waits for the result ("disappeared"),
  // depending on whether the start-up grace of health_timeout_s had passed.
  EXPECT_NE(failed->reason().find("ur_driver"), std::string::npos) << failed->reason();
  EXPECT_LE(harness.pushes(), 1);
}

// The configuration error of loading `yaml` ("" when it loads).
std::string LoadError(const std::string& yaml) {
  try {
    ConfigReader config = ConfigReader::Parse(yaml, "test.yaml");
    PlannerNodeOptions::Load(config, ComponentArgs{});
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(PlannerNodeTest, UnknownPlannerIsRefusedAtLoad) {
  EXPECT_NE(LoadError("planner:\n  default: gpt\n"), "");
  // The learned planner's stop rule and push choice: the values they know, and any other
  // refused naming the key.
  ConfigReader graph_stop = ConfigReader::Parse("planner:\n  learned_stop: graph\n", "test.yaml");
  EXPECT_EQ(PlannerNodeOptions::Load(graph_stop, ComponentArgs{}).learned_stop,
            learned::StopRule::kGraph);
  EXPECT_NE(LoadError("planner:\n  learned_stop: oracle\n").find("learned_stop"),
            std::string::npos);
  ConfigReader objects = ConfigReader::Parse("planner:\n  learned_push: objects\n", "test.yaml");
  EXPECT_EQ(PlannerNodeOptions::Load(objects, ComponentArgs{}).learned_push,
            learned::PushChoice::kObjects);
  EXPECT_NE(LoadError("planner:\n  learned_push: cells\n").find("learned_push"), std::string::npos);
}

TEST(PlannerNodeTest, TheShippedConfigRunsTheGruOnItsShippedWeights) {
  const char* source = std::getenv("MQA_SOURCE_DIR");
  ASSERT_NE(source, nullptr);
  ConfigReader shipped = ConfigReader::LoadFile(std::string(source) + "/deploy/planner.yaml");
  const PlannerNodeOptions o = PlannerNodeOptions::Load(shipped, ComponentArgs{});
  shipped.Finish();
  EXPECT_EQ(o.default_planner, "gru");
  EXPECT_EQ(o.model_path, std::string(source) + "/deploy/models/planner_gru.pt");
  EXPECT_TRUE(std::filesystem::is_regular_file(o.model_path)) << o.model_path;
  EXPECT_EQ(o.learned_stop, learned::StopRule::kGraph);
}

// An untrained tiny GRU planner (seeded) saved under the test's temporary directory.
std::string SaveTinyGru(const std::string& name, int seed) {
  learned::PlannerModelConfig c;
  c.encoder = "gru";
  c.image_size = 16;
  c.image_dim = c.hidden = 32;
  c.question_dim = 16;
  c.vocabulary = learned::Vocabulary::Build({"Is there a key in the bin?"});
  const std::string path = ::testing::TempDir() + "/" + name;
  learned::PlannerModel(c, seed).Save(path);
  return path;
}

// The learned planner (components/planner/learned): a missing model refuses its requests
// FAILED naming the file; a learned default without its model does not start; with a model
// it reads the frames and ends DONE (stop or max steps) without crashing.
TEST(PlannerNodeTest, ALearnedDefaultWithoutItsModelDoesNotStart) {
  setenv("MQA_DOMAIN_ID", "173", 1);
  PlannerNodeOptions o = Options();
  o.default_planner = "gru";
  o.model_path = ::testing::TempDir() + "/no_such_planner_gru.pt";
  try {
    PlannerNode node(o);
    ADD_FAILURE() << "started without its model";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_planner_gru.pt"), std::string::npos) << e.what();
  }
}

TEST(PlannerNodeTest, TheLearnedPlannerRunsOverDdsAndAMissingModelIsNamed) {
  setenv("MQA_DOMAIN_ID", "174", 1);
  PlannerNodeOptions o = Options();
  o.model_path = ::testing::TempDir() + "/missing_planner.pt";
  {
    Harness harness(/*driver_alive=*/true);
    PlannerNode node(o);
    harness.Start(&node);
    harness.Request("q-missing", "EXIST", 3, "gru", "Is there a key in the bin?");
    auto failed = harness.Final("q-missing");
    ASSERT_TRUE(failed.has_value());
    EXPECT_EQ(failed->state(), mqa::msg::EXPLORATION_FAILED);
    EXPECT_NE(failed->reason().find("missing_planner.pt"), std::string::npos) << failed->reason();
    EXPECT_EQ(harness.pushes(), 0);
  }
  o.model_path = SaveTinyGru("planner_node_test_gru.pt", 1);
  setenv("MQA_DOMAIN_ID", "175", 1);
  Harness harness(/*driver_alive=*/true);
  PlannerNode node(o);
  harness.Start(&node);
  harness.Request("q-lstm", "EXIST", 3, "lstm", "Is there a key in the bin?");
  auto other = harness.Final("q-lstm");
  ASSERT_TRUE(other.has_value());
  EXPECT_EQ(other->state(), mqa::msg::EXPLORATION_FAILED);
  EXPECT_NE(other->reason().find("holds a gru planner"), std::string::npos) << other->reason();
  harness.Request("q-gru", "EXIST", 2, "gru", "Is there a key in the bin?");
  auto done = harness.Final("q-gru");
  ASSERT_TRUE(done.has_value());
  EXPECT_EQ(done->state(), mqa::msg::EXPLORATION_DONE) << done->reason();
  EXPECT_EQ(done->planner(), "gru");
  EXPECT_LE(done->pushes_used(), 2u);
  EXPECT_EQ(static_cast<int>(done->pushes_used()), harness.pushes());
}

// learned_stop: graph. The untrained learner only chooses where to push: the graph planner's
// evidence rule on the estimated graph keeps it pushing while the key lies under the book and
// stops it once the graph shows the key, whatever its stop class says.
TEST(PlannerNodeTest, TheGraphStopRuleStopsTheLearnerWhenTheEvidenceShows) {
  PlannerNodeOptions o = Options();
  o.model_path = SaveTinyGru("planner_node_test_graph_stop.pt", 2);
  o.learned_stop = learned::StopRule::kGraph;
  setenv("MQA_DOMAIN_ID", "176", 1);
  Harness harness(/*driver_alive=*/true);
  PlannerNode node(o);
  harness.Start(&node);
  harness.Request("q-graph-stop", "EXIST", 3, "gru", "Is there a key in the bin?");
  auto done = harness.Final("q-graph-stop");
  ASSERT_TRUE(done.has_value());
  EXPECT_EQ(done->state(), mqa::msg::EXPLORATION_DONE) << done->reason();
  EXPECT_EQ(done->pushes_used(), 1u) << done->reason();
  EXPECT_EQ(done->step(), 1u);
  EXPECT_EQ(harness.pushes(), 1);
  EXPECT_NE(done->reason().find("graph evidence rule"), std::string::npos) << done->reason();
}

}  // namespace
}  // namespace mqa::planner
