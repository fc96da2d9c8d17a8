#include "components/graph_store/graph_store_node.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "components/common/dds/conversions.h"
#include "components/common/scene_graph/mask_rle.h"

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
  g.relations.mode = graph::ParseRelationMode(s.GetChoice("relations", {"paper", "mask"}, "paper"));
  g.alignment = ParseAlignmentMode(s.GetChoice("alignment", {"tracked", "paper"}, "tracked"));
  g.seen_threshold = s.GetDouble("seen_threshold", g.seen_threshold, 0.0, 1.0);
  g.push_length_px = s.GetDouble("push_length_px", g.push_length_px, 1.0, 224.0);
  g.push_half_width_px = s.GetDouble("push_half_width_px", g.push_half_width_px, 0.0, 112.0);
  g.max_match_distance_px =
      s.GetDouble("max_match_distance_px", g.max_match_distance_px, 1.0, 448.0);
  g.unassigned_cost = s.GetDouble("unassigned_cost", g.unassigned_cost, 0.01, 100.0);
  g.relations.touch_radius_px =
      static_cast<int>(s.GetInt("mask_touch_radius_px", g.relations.touch_radius_px, 1, 10));
  g.relations.depth_step_m = s.GetDouble("mask_depth_step_m", g.relations.depth_step_m, 0.0, 1.0);
  s.Finish();
  return o;
}

// ---- conversions -------------------------------------------------------------------

graph::FrameDetections FromWire(const mqa::msg::Detections& w) {
  graph::FrameDetections f;
  f.episode_id = w.episode_id();
  f.step = static_cast<int>(w.step());
  f.width = static_cast<int>(w.width());
  f.height = static_cast<int>(w.height());
  for (const mqa::msg::Detection& wd : w.detections()) {
    graph::Detection d;
    d.id = wd.id();
    d.category = wd.category();
    d.score = wd.score();
    d.bbox = graph::BoxPx{wd.bbox().x(), wd.bbox().y(), wd.bbox().width(), wd.bbox().height()};
    d.visible_fraction = wd.visible_fraction();
    if (!wd.mask_runs().empty()) d.mask = graph::DecodeRle(wd.mask_runs(), f.width, f.height);
    d.p_W = graph::Vec3{wd.p_WO().x(), wd.p_WO().y(), wd.p_WO().z()};
    f.detections.push_back(std::move(d));
  }
  return f;
}

mqa::msg::SceneGraph ToWire(const graph::SceneGraph& c) {
  mqa::msg::SceneGraph w;
  w.episode_id(c.episode_id);
  w.step(static_cast<uint32_t>(c.step));
  w.stamp(dds::WireNow());
  for (const graph::Node& n : c.nodes) {
    mqa::msg::SceneNode wn;
    wn.id(n.id);
    wn.category(n.category);
    wn.score(static_cast<float>(n.score));
    mqa::msg::BoundingBox2D box;
    box.x(static_cast<float>(n.bbox.x));
    box.y(static_cast<float>(n.bbox.y));
    box.width(static_cast<float>(n.bbox.w));
    box.height(static_cast<float>(n.bbox.h));
    wn.bbox(box);
    wn.visible_fraction(static_cast<float>(n.visible_fraction));
    mqa::msg::Point3 p;
    p.x(n.p_W.x);
    p.y(n.p_W.y);
    p.z(n.p_W.z);
    wn.p_WO(p);
    wn.mask_area_px(static_cast<uint32_t>(std::max(n.mask_area_px, 0)));
    wn.first_step(static_cast<uint32_t>(n.first_step));
    wn.last_step(static_cast<uint32_t>(n.last_step));
    wn.seen(n.seen);
    wn.visible_now(n.visible_now);
    wn.max_visible_fraction(static_cast<float>(n.max_visible_fraction));
    w.nodes().push_back(std::move(wn));
  }
  for (const graph::Edge& e : c.edges) {
    mqa::msg::SceneEdge we;
    we.src(e.src);
    we.dst(e.dst);
    we.relation(e.relation == graph::Relation::kAbove   ? mqa::msg::RELATION_ABOVE
                : e.relation == graph::Relation::kBelow ? mqa::msg::RELATION_BELOW
                                                        : mqa::msg::RELATION_NEARBY);
    we.step(static_cast<uint32_t>(e.step));
    we.source(e.source == graph::EdgeSource::kObservedNow       ? mqa::msg::EDGE_OBSERVED_NOW
              : e.source == graph::EdgeSource::kObservedEarlier ? mqa::msg::EDGE_OBSERVED_EARLIER
                                                                : mqa::msg::EDGE_INFERRED);
    w.edges().push_back(we);
  }
  return w;
}

graph::SceneGraph FromWire(const mqa::msg::SceneGraph& w) {
  graph::SceneGraph c;
  c.episode_id = w.episode_id();
  c.step = static_cast<int>(w.step());
  for (const mqa::msg::SceneNode& wn : w.nodes()) {
    graph::Node n;
    n.id = wn.id();
    n.category = wn.category();
    n.score = wn.score();
    n.bbox = graph::BoxPx{wn.bbox().x(), wn.bbox().y(), wn.bbox().width(), wn.bbox().height()};
    n.visible_fraction = wn.visible_fraction();
    n.p_W = graph::Vec3{wn.p_WO().x(), wn.p_WO().y(), wn.p_WO().z()};
    n.mask_area_px = static_cast<int>(wn.mask_area_px());
    n.first_step = static_cast<int>(wn.first_step());
    n.last_step = static_cast<int>(wn.last_step());
    n.seen = wn.seen();
    n.visible_now = wn.visible_now();
    n.max_visible_fraction = wn.max_visible_fraction();
    c.nodes.push_back(std::move(n));
  }
  for (const mqa::msg::SceneEdge& we : w.edges()) {
    graph::Edge e;
    e.src = we.src();
    e.dst = we.dst();
    e.relation = we.relation() == mqa::msg::RELATION_ABOVE   ? graph::Relation::kAbove
                 : we.relation() == mqa::msg::RELATION_BELOW ? graph::Relation::kBelow
                                                             : graph::Relation::kNearby;
    e.step = static_cast<int>(we.step());
    e.source = we.source() == mqa::msg::EDGE_OBSERVED_NOW ? graph::EdgeSource::kObservedNow
               : we.source() == mqa::msg::EDGE_OBSERVED_EARLIER
                   ? graph::EdgeSource::kObservedEarlier
                   : graph::EdgeSource::kInferred;
    c.edges.push_back(e);
  }
  return c;
}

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
    graph::FrameDetections frame = FromWire(d);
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
    updated = &GraphOf(frame.episode_id).Update(frame, observed.depth, push);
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
  graph_pub_.Publish(ToWire(graph));
  health().CountOut();
}

}  // namespace mqa::graph_store
