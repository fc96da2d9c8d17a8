// The graph store node over DDS in one process: a scripted frame (Observation +
// Detections) gives a SceneGraph with its episode and step, a late joiner gets
// the latest graph, bad input is counted and ignored, and a restarted node
// republishes the stored graph and continues the episode with the same ids.

#include "components/graph_store/graph_store_node.h"

#include <gtest/gtest.h>

#include <condition_variable>
#include <filesystem>
#include <mutex>

#include "components/common/config/deploy_path.h"
#include "components/common/dds/conversions.h"
#include "components/common/dds/scene_graph_wire.h"
#include "components/common/scene_graph/mask_rle.h"

namespace mqa::graph_store {
namespace {

constexpr int kDomain = 93;  // this test binary's own DDS domain
constexpr int kSize = 224;

namespace fs = std::filesystem;

dds::ParticipantOptions PeerOptions(const std::string& name) {
  dds::ParticipantOptions o;
  o.domain_id = kDomain;
  o.name = name;
  return o;
}

GraphStoreNodeOptions NodeOptionsIn(const fs::path& dir) {
  GraphStoreNodeOptions o;
  o.node.component_name = "graph_store";
  o.node.dds.domain_id = kDomain;
  o.node.dds.name = "graph_store";
  o.data_dir = dir.string();
  return o;
}

// Graphs received on rt/mqa/scene_graph.
class GraphInbox {
 public:
  explicit GraphInbox(dds::Participant& p)
      : sub_(p, dds::topics::kSceneGraph,
             [this](const mqa::msg::SceneGraph& g, const dds::ReceiveInfo&) {
               std::lock_guard<std::mutex> lock(mutex_);
               graphs_.push_back(dds::FromWire(g));
               cv_.notify_all();
             }) {}
  // The first graph of (episode, step), waiting up to `timeout_s`.
  std::optional<graph::SceneGraph> WaitFor(const std::string& episode, int step, double timeout_s) {
    std::unique_lock<std::mutex> lock(mutex_);
    std::optional<graph::SceneGraph> found;
    cv_.wait_for(lock, std::chrono::duration<double>(timeout_s), [&] {
      for (const auto& g : graphs_) {
        if (g.episode_id == episode && g.step == step) found = g;
      }
      return found.has_value();
    });
    return found;
  }
  size_t count() {
    std::lock_guard<std::mutex> lock(mutex_);
    return graphs_.size();
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<graph::SceneGraph> graphs_;
  dds::Subscriber<mqa::msg::SceneGraphPubSubType> sub_;
};

// A rectangle mask's detection on the wire.
mqa::msg::Detection WireDet(int id, const std::string& category, int u0, int v0, int w, int h) {
  graph::Mask m{kSize, kSize, std::vector<uint8_t>(kSize * kSize, 0)};
  for (int v = v0; v < v0 + h; ++v) {
    for (int u = u0; u < u0 + w; ++u) m.data[v * kSize + u] = 1;
  }
  mqa::msg::Detection d;
  d.id(id);
  d.category(category);
  d.score(0.9f);
  mqa::msg::BoundingBox2D box;
  box.x(u0);
  box.y(v0);
  box.width(w);
  box.height(h);
  d.bbox(box);
  d.visible_fraction(1.0f);
  d.mask_runs(graph::EncodeRle(m));
  return d;
}

mqa::msg::Detections WireFrame(const std::string& episode, int step,
                               std::vector<mqa::msg::Detection> dets) {
  mqa::msg::Detections d;
  d.episode_id(episode);
  d.step(step);
  d.width(kSize);
  d.height(kSize);
  d.backend("ground-truth");
  d.detections(std::move(dets));
  return d;
}

mqa::msg::Observation WireObservation(const std::string& episode, int step, uint64_t action_id) {
  mqa::msg::Observation o;
  o.episode_id(episode);
  o.step(step);
  o.action_id(action_id);
  const std::vector<float> depth(kSize * kSize, 1.0f);
  dds::FillImage(kSize, kSize, "32FC1", depth.data(), o.depth());
  const std::vector<uint8_t> color(kSize * kSize * 3, 128);
  dds::FillImage(kSize, kSize, "rgb8", color.data(), o.color());
  return o;
}

// A test peer publishing what the sim, perception, planner and driver would.
struct Peer {
  Peer()
      : participant(PeerOptions("peer")),
        observations(participant, dds::topics::kObservation),
        detections(participant, dds::topics::kDetections),
        pushes(participant, dds::topics::kPushAction),
        results(participant, dds::topics::kActionResult) {}

  // Publishes a frame until its graph arrives (detections are best effort).
  std::optional<graph::SceneGraph> SendFrame(GraphInbox& inbox, const mqa::msg::Observation& o,
                                             const mqa::msg::Detections& d) {
    observations.Publish(o);
    for (int attempt = 0; attempt < 50; ++attempt) {
      detections.Publish(d);
      if (auto g = inbox.WaitFor(d.episode_id(), static_cast<int>(d.step()), 0.2)) return g;
    }
    return std::nullopt;
  }

  dds::Participant participant;
  dds::Publisher<mqa::msg::ObservationPubSubType> observations;
  dds::Publisher<mqa::msg::DetectionsPubSubType> detections;
  dds::Publisher<mqa::msg::PushActionPubSubType> pushes;
  dds::Publisher<mqa::msg::ActionResultPubSubType> results;
};

fs::path FreshDir(const std::string& name) {
  const fs::path dir = fs::current_path() / "graph_store_node_test" / name;
  fs::remove_all(dir);
  return dir;  // the node creates it
}

TEST(GraphStoreNodeTest, FrameInGraphOutLateJoinerAndRestart) {
  const fs::path dir = FreshDir("restart");
  Peer peer;
  int book = 0, cup = 0;
  {
    GraphStoreNode node(NodeOptionsIn(dir));
    GraphInbox inbox(peer.participant);
    ASSERT_TRUE(peer.detections.WaitForSubscribers(1, 10.0));
    ASSERT_TRUE(peer.observations.WaitForSubscribers(1, 10.0));
    const auto g0 = peer.SendFrame(
        inbox, WireObservation("ep-a", 0, 0),
        WireFrame("ep-a", 0,
                  {WireDet(5, "book", 40, 40, 30, 30), WireDet(6, "cup", 150, 150, 20, 20)}));
    ASSERT_TRUE(g0.has_value());
    ASSERT_EQ(g0->nodes.size(), 2u);
    book = g0->nodes[0].category == "book" ? g0->nodes[0].id : g0->nodes[1].id;
    cup = g0->nodes[0].category == "cup" ? g0->nodes[0].id : g0->nodes[1].id;
    EXPECT_TRUE(g0->nodes[0].visible_now);
    EXPECT_GT(g0->nodes[0].mask_area_px, 0);

    // A late joiner gets the latest graph (transient local).
    GraphInbox late(peer.participant);
    EXPECT_TRUE(late.WaitFor("ep-a", 0, 10.0).has_value());

    // Bad input (a NaN box) is ignored: no graph for step 1, the node lives on.
    mqa::msg::Detections bad = WireFrame("ep-a", 1, {WireDet(5, "book", 40, 40, 30, 30)});
    bad.detections()[0].bbox().x(std::nanf(""));
    peer.observations.Publish(WireObservation("ep-a", 1, 0));
    peer.detections.Publish(bad);
    EXPECT_FALSE(inbox.WaitFor("ep-a", 1, 1.0).has_value());
    EXPECT_TRUE(dds::WaitUntil([&] { return node.health().CalcReport().errors >= 1; }, 10.0));
    EXPECT_NE(node.health().CalcReport().message.find("box"), std::string::npos)
        << node.health().CalcReport().message;
  }
  // Restart: the stored graph is republished, then the episode continues.
  GraphStoreNode node(NodeOptionsIn(dir));
  GraphInbox inbox(peer.participant);
  const auto restored = inbox.WaitFor("ep-a", 0, 10.0);
  ASSERT_TRUE(restored.has_value());
  EXPECT_EQ(restored->nodes.size(), 2u);
  ASSERT_TRUE(peer.detections.WaitForSubscribers(1, 10.0));
  ASSERT_TRUE(peer.pushes.WaitForSubscribers(1, 10.0));
  ASSERT_TRUE(peer.results.WaitForSubscribers(1, 10.0));
  // The planner pushes the book 52 px along +u from pixel (36, 52); the driver accepts.
  mqa::msg::PushAction push;
  push.episode_id("ep-a");
  push.step(1);
  push.action_id(77);
  push.grid_x(4);
  push.grid_y(6);
  push.direction(0);
  peer.pushes.Publish(push);
  mqa::msg::ActionResult result;
  result.episode_id("ep-a");
  result.step(1);
  result.action_id(77);
  result.accepted(true);
  result.objects_moved({999});  // truth the node must not use
  peer.results.Publish(result);
  const auto g2 = peer.SendFrame(
      inbox, WireObservation("ep-a", 2, 77),
      WireFrame("ep-a", 2,
                {WireDet(8, "book", 92, 40, 30, 30), WireDet(9, "cup", 150, 150, 20, 20)}));
  ASSERT_TRUE(g2.has_value());
  ASSERT_EQ(g2->nodes.size(), 2u) << graph::ToJson(*g2);
  ASSERT_NE(g2->FindNode(book), nullptr);
  EXPECT_EQ(g2->FindNode(book)->bbox.x, 92);
  EXPECT_EQ(g2->FindNode(book)->first_step, 0);
  EXPECT_EQ(g2->FindNode(cup)->last_step, 2);
  // Every step is in the store.
  GraphDb reader(NodeOptionsIn(dir).DatabasePath(), GraphDb::Mode::kReadOnly);
  const std::vector<StepSummary> steps = reader.ListSteps("ep-a");
  ASSERT_EQ(steps.size(), 2u);
  EXPECT_EQ(steps[0].step, 0);
  EXPECT_EQ(steps[1].step, 2);
  // The store keeps the nodes' placements (JSON version 2), and so does the wire
  // (SceneNode.placements): the published graph is the stored one, the book's move included.
  std::optional<graph::SceneGraph> stored = reader.LoadLatest();
  ASSERT_TRUE(stored.has_value());
  const graph::Node* stored_book = stored->FindNode(book);
  ASSERT_NE(stored_book, nullptr);
  ASSERT_EQ(stored_book->placements.size(), 2u);
  EXPECT_EQ(stored_book->placements[1].step, 2);
  EXPECT_EQ(stored_book->placements[1].bbox.x, 92);
  EXPECT_EQ(g2->FindNode(book)->placements, stored_book->placements);
  EXPECT_EQ(*stored, *g2);
}

// relations: learned reads its forest at load: a missing one is an error naming the key.
TEST(GraphStoreNodeOptions, ALearnedRelationModelIsCheckedAtLoad) {
  ComponentArgs args;
  args.domain_id = kDomain;
  ConfigReader ok = ConfigReader::Parse("graph_store:\n  relations: mask\n", "store.yaml");
  EXPECT_EQ(GraphStoreNodeOptions::Load(ok, args).graph.relations.mode, graph::RelationMode::kMask);
  // The shipped forest (deploy/models/relations.forest, the default relation_model) loads.
  ConfigReader shipped = ConfigReader::Parse("graph_store:\n  relations: learned\n", "store.yaml");
  const GraphStoreNodeOptions learned = GraphStoreNodeOptions::Load(shipped, args);
  EXPECT_EQ(learned.graph.relations.mode, graph::RelationMode::kLearned);
  ASSERT_NE(learned.graph.relations.scorer, nullptr);
  EXPECT_FALSE(learned.graph.relations.scorer->categories().empty());
  // The shipped file (deploy/graph_store.yaml) uses it, at a threshold of its own.
  ConfigReader file = ConfigReader::LoadFile(DeployPath("graph_store.yaml"));
  const GraphStoreNodeOptions as_shipped = GraphStoreNodeOptions::Load(file, args);
  file.Finish();
  EXPECT_EQ(as_shipped.graph.relations.mode, graph::RelationMode::kLearned);
  ASSERT_NE(as_shipped.graph.relations.scorer, nullptr);
  EXPECT_GT(as_shipped.graph.relations.learned_threshold, 0);
  EXPECT_LT(as_shipped.graph.relations.learned_threshold, 1);
  ConfigReader bad = ConfigReader::Parse(
      "graph_store:\n  relations: learned\n  relation_model: /nonexistent/relations.forest\n",
      "store.yaml");
  try {
    GraphStoreNodeOptions::Load(bad, args);
    ADD_FAILURE() << "a missing relation model must not load";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("graph_store.relation_model"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("/nonexistent/relations.forest"), std::string::npos);
  }
}

}  // namespace
}  // namespace mqa::graph_store
