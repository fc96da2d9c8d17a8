#include "components/graph_store/graph_store_node.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "components/common/config/deploy_path.h"
#include "components/common/dds/conversions.h"
#include "components/common/dds/scene_graph_wire.h"
#include "components/common/scene_graph/relation_forest.h"

namespace mqa::graph_store {

namespace {
constexpr size_t kMaxPushes = 64;  // pushes remembered by action id

int64_t NowUnixNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}
}  // namespace

// ---- options -------------------------------------------------------------------

std::string GraphStoreNodeOptions::DatabasePath() const {
  return (std::filesystem::path(data_dir) / database_file).string();
}

GraphStoreNodeOptions GraphStoreNodeOptions::Load(ConfigReader& config, const ComponentArgs& args) {
  GraphStoreNodeOptions o;
  o.node = NodeOptions::LoadComponent(config, args.domain_id, "graph_store");
  ConfigReader s = config.Child("graph_store");
  o.data_dir = s.GetString("data_dir", o.data_dir);
  if (o.data_dir.empty()) s.Fail("data_dir", "must not be empty");
  o.database_file = s.GetString("database_file", o.database_file);
  if (o.database_file.empty() || o.database_file.find('/') != std::string::npos) {
    s.Fail("database_file", "expected a file name (no '/'), got '" + o.database_file + "'");
  }
  o.fsync_each_step = s.GetBool("fsync_each_step", o.fsync_each_step);
  o.frame_cache = static_cast<int>(s.GetInt("frame_cache", o.frame_cache, 1, 1000));
  o.episode_cache = static_cast<int>(s.GetInt("episode_cache", o.episode_cache, 1, 100));
  DynamicGraphOptions& g = o.graph;
  const std::string relations = s.GetChoice("relations", {"paper", "mask", "learned"}, "paper");
  // relations: learned reads its forest (a path relative to deploy/, or absolute).
  const std::string model = s.GetString("relation_model", "models/relations.forest");
  const std::string relation_model =
      model.empty() || model.front() == '/' ? model : DeployPath(model);
  try {
    graph::UseRelationMode(relations, relation_model, &g.relations);
  } catch (const std::exception& e) {
    s.Fail("relation_model", e.what());
  }
  g.relations.learned_threshold =
      s.GetDouble("relation_threshold", g.relations.learned_threshold, -1.0, 1.0);
  g.alignment = ParseAlignmentMode(s.GetChoice("alignment", {"tracked", "paper"}, "tracked"));
  g.seen_threshold = s.GetDouble("seen_threshold", g.seen_threshold, 0.0, 1.0);
  g.push_length_px = s.GetDouble("push_length_px", g.push_length_px, 1.0, 224.0);
  g.push_half_width_px = s.GetDouble("push_half_width_px", g.push_half_width_px, 0.0, 112.0);
  g.max_match_distance_px =
      s.GetDouble("max_match_distance_px", g.max_match_distance_px, 1.0, 448.0);
  g.unassigned_cost = s.GetDouble("unassigned_cost", g.unassigned_cost, 0.01, 100.0);
  g.category_switch_min_iou =
      s.GetDouble("category_switch_min_iou", g.category_switch_min_iou, 0.0, 2.0);
  g.category_switch_cost = s.GetDouble("category_switch_cost", g.category_switch_cost, 0.0, 100.0);
  g.relations.touch_radius_px =
      static_cast<int>(s.GetInt("mask_touch_radius_px", g.relations.touch_radius_px, 1, 10));
  g.relations.depth_step_m = s.GetDouble("mask_depth_step_m", g.relations.depth_step_m, 0.0, 1.0);
  g.relations.step_radius_px =
      static_cast<int>(s.GetInt("mask_step_radius_px", g.relations.step_radius_px, 1, 16));
  g.relations.through_stack_overlap_px = s.GetDouble(
      "mask_through_stack_overlap_px", g.relations.through_stack_overlap_px, 0.0, 224.0 * 224.0);
  g.drop_refuted = s.GetBool("drop_refuted", g.drop_refuted);
  g.refute_depth_m = s.GetDouble("refute_depth_m", g.refute_depth_m, 0.0, 0.1);
  g.reveal_min_px = static_cast<int>(s.GetInt("reveal_min_px", g.reveal_min_px, 0, 224 * 224));
  s.Finish();
  return o;
}

// ---- conversions -------------------------------------------------------------------

graph::DepthMap DepthFromWire(const sensor_msgs::msg::Image& image) {
  dds::ValidateImage(image);
  if (image.encoding() != "32FC1") {
    throw std::invalid_argument("depth image: expected 32FC1, got " + image.encoding());
  }
  graph::DepthMap depth;
  depth.width = static_cast<int>(image.width());
  depth.height = static_cast<int>(image.height());
  depth.data.resize(static_cast<size_t>(depth.width) * depth.height);
  for (uint32_t v = 0; v < image.height(); ++v) {
    std::memcpy(&depth.data[static_cast<size_t>(v) * image.width()],
                image.data().data() + static_cast<size_t>(v) * image.step(), image.width() * 4);
  }
  return depth;
}

// ---- node -----------------------------------------------------------------------

GraphStoreNode::GraphStoreNode(GraphStoreNodeOptions options)
    : Node(options.node),
      options_(std::move(options)),
      graph_pub_(participant(), dds::topics::kSceneGraph) {
  // The database (its directory created when absent); a failure here stops start-up.
  std::filesystem::create_directories(options_.data_dir);
  db_ = std::make_unique<GraphDb>(options_.DatabasePath(), GraphDb::Mode::kReadWrite,
                                  options_.fsync_each_step);
  // Continue where the last run stopped: its latest graph, republished.
  if (std::optional<graph::SceneGraph> latest = db_->LoadLatest()) {
    DynamicGraph g(options_.graph);
    g.Restore(*latest);
    graphs_.emplace(latest->episode_id, std::move(g));
    episode_order_.push_back(latest->episode_id);
    Publish(*latest);
  }
  // Callbacks only copy and post; the work queue does the rest.
  observation_sub_ = std::make_unique<dds::Subscriber<mqa::msg::ObservationPubSubType>>(
      participant(), dds::topics::kObservation,
      [this](const mqa::msg::Observation& o, const dds::ReceiveInfo&) {
        health().CountIn();
        work_.Post([this, o] { OnObservation(o); });
      });
  detections_sub_ = std::make_unique<dds::Subscriber<mqa::msg::DetectionsPubSubType>>(
      participant(), dds::topics::kDetections,
      [this](const mqa::msg::Detections& d, const dds::ReceiveInfo&) {
        health().CountIn();
        work_.Post([this, d] { OnDetections(d); });
      });
  push_sub_ = std::make_unique<dds::Subscriber<mqa::msg::PushActionPubSubType>>(
      participant(), dds::topics::kPushAction,
      [this](const mqa::msg::PushAction& a, const dds::ReceiveInfo&) {
        health().CountIn();
        work_.Post([this, a] { OnPush(a); });
      });
  result_sub_ = std::make_unique<dds::Subscriber<mqa::msg::ActionResultPubSubType>>(
      participant(), dds::topics::kActionResult,
      [this](const mqa::msg::ActionResult& r, const dds::ReceiveInfo&) {
        health().CountIn();
        work_.Post([this, r] { OnResult(r); });
      });
  health().SetState(HealthState::kOk, "database " + options_.DatabasePath());
}

GraphStoreNode::~GraphStoreNode() {
  result_sub_.reset();
  push_sub_.reset();
  detections_sub_.reset();
  observation_sub_.reset();
  work_.Stop();
  StopHealth();
}

void GraphStoreNode::OnObservation(const mqa::msg::Observation& o) {
  try {
    if (o.episode_id().empty()) throw std::invalid_argument("episode_id: empty");
    Observed observed;
    observed.depth = DepthFromWire(o.depth());
    observed.action_id = o.action_id();
    const FrameKey key{o.episode_id(), static_cast<int>(o.step())};
    // Keep the last few, newest last (a repeat replaces its older copy).
    observed_.erase(std::remove_if(observed_.begin(), observed_.end(),
                                   [&](const auto& entry) { return entry.first == key; }),
                    observed_.end());
    observed_.emplace_back(key, std::move(observed));
    while (observed_.size() > static_cast<size_t>(options_.frame_cache)) observed_.pop_front();
    TryJoin(key, true);
  } catch (const std::exception& e) {
    health().CountError(std::string("observation ignored: ") + e.what());
  }
}

void GraphStoreNode::OnDetections(const mqa::msg::Detections& d) {
  try {
    graph::FrameDetections frame = dds::FromWire(d);
    if (frame.episode_id.empty()) throw std::invalid_argument("episode_id: empty");
    const FrameKey key{frame.episode_id, frame.step};
    unjoined_.erase(std::remove_if(unjoined_.begin(), unjoined_.end(),
                                   [&](const auto& entry) { return entry.first == key; }),
                    unjoined_.end());
    unjoined_.emplace_back(key, std::move(frame));
    while (unjoined_.size() > static_cast<size_t>(options_.frame_cache)) {
      // The oldest waits too long: without its push if only that is missing, else dropped.
      const FrameKey dropped = unjoined_.front().first;
      if (!TryJoin(dropped, /*wait_for_push=*/false)) {
        health().CountError("detections dropped: no observation for episode '" + dropped.first +
                            "' step " + std::to_string(dropped.second));
        unjoined_.pop_front();
      }
    }
    TryJoin(key, true);
  } catch (const std::exception& e) {
    health().CountError(std::string("detections ignored: ") + e.what());
  }
}

void GraphStoreNode::OnPush(const mqa::msg::PushAction& a) {
  if (a.stop()) return;
  // Accepted until the driver says otherwise: an observation that follows this
  // action id shows it was executed.
  pushes_[a.action_id()] = PushCore{a.grid_x(), a.grid_y(), a.direction(), true};
  while (pushes_.size() > kMaxPushes) pushes_.erase(pushes_.begin());
  // Frames that waited for this push go now.
  std::vector<FrameKey> waiting;
  for (const auto& [key, frame] : unjoined_) waiting.push_back(key);
  for (const FrameKey& key : waiting) TryJoin(key, true);
}

void GraphStoreNode::OnResult(const mqa::msg::ActionResult& r) {
  // Only whether it was accepted; objects_moved is simulator truth and unused.
  const auto it = pushes_.find(r.action_id());
  if (it != pushes_.end()) it->second.accepted = r.accepted();
}

bool GraphStoreNode::TryJoin(const FrameKey& key, bool wait_for_push) {
  const auto obs = std::find_if(observed_.begin(), observed_.end(),
                                [&](const auto& entry) { return entry.first == key; });
  const auto det = std::find_if(unjoined_.begin(), unjoined_.end(),
                                [&](const auto& entry) { return entry.first == key; });
  if (obs == observed_.end() || det == unjoined_.end()) return false;
  // The frame follows a push not heard of yet (topics race): wait for it.
  const uint64_t action_id = obs->second.action_id;
  if (wait_for_push && action_id != 0 && !pushes_.count(action_id)) return false;
  const graph::FrameDetections frame = std::move(det->second);
  unjoined_.erase(det);
  Process(frame, obs->second);
  return true;
}

void GraphStoreNode::Process(const graph::FrameDetections& frame, const Observed& observed) {
  std::optional<PushCore> push;
  if (observed.action_id != 0) {
    const auto it = pushes_.find(observed.action_id);
    if (it != pushes_.end() && it->second.accepted) push = it->second;
  }
  const graph::SceneGraph* updated = nullptr;
  try {
    DynamicGraph& g = GraphOf(frame.episode_id);
    // The first frame after a reset (step 0, no push) starts the episode's graph afresh,
    // also when an earlier run used the same episode id.
    if (frame.step == 0 && observed.action_id == 0 && !g.empty()) g = DynamicGraph(options_.graph);
    updated = &g.Update(frame, observed.depth, push);
  } catch (const std::exception& e) {  // bad input, or a stored graph that cannot be read
    health().CountError("frame of episode '" + frame.episode_id + "' step " +
                        std::to_string(frame.step) + " ignored: " + e.what());
    return;
  }
  // Persist, then publish (a store failure is reported, the graph still goes out).
  try {
    db_->WriteStep(*updated, NowUnixNs());
  } catch (const std::exception& e) {
    health().CountError(std::string("graph db write failed: ") + e.what());
  }
  Publish(*updated);
}

DynamicGraph& GraphStoreNode::GraphOf(const std::string& episode_id) {
  episode_order_.erase(std::remove(episode_order_.begin(), episode_order_.end(), episode_id),
                       episode_order_.end());
  episode_order_.push_back(episode_id);
  auto it = graphs_.find(episode_id);
  if (it == graphs_.end()) {
    // A new episode, or one evicted from memory: continue from the store if it has it.
    DynamicGraph g(options_.graph);
    if (std::optional<graph::SceneGraph> stored = db_->LoadLatest(episode_id)) g.Restore(*stored);
    it = graphs_.emplace(episode_id, std::move(g)).first;
  }
  while (episode_order_.size() > static_cast<size_t>(options_.episode_cache)) {
    graphs_.erase(episode_order_.front());
    episode_order_.pop_front();
  }
  return it->second;
}

void GraphStoreNode::Publish(const graph::SceneGraph& graph) {
  mqa::msg::SceneGraph wire = dds::ToWire(graph);
  wire.stamp(dds::WireNow());
  graph_pub_.Publish(wire);
  health().CountOut();
}

}  // namespace mqa::graph_store
