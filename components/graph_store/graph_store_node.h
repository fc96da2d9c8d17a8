#pragma once
// GraphStoreNode: the dynamic scene graph on DDS, a thin shell around
// DynamicGraph (alignment, relations) and GraphDb (SQLite history).
//
// Subscribes  rt/mqa/observation   (episode, step, the push it follows, depth 32FC1):
//                                  the last `frame_cache` depth maps, keyed by (episode, step)
//             rt/mqa/detections    joined to the observation of the same episode and step
//                                  (and held until the push that observation follows is
//                                  known, or until frame_cache newer frames wait)
//             rt/mqa/push_action   grid cell and direction, by action id
//             rt/mqa/action_result whether the driver accepted it (never objects_moved:
//                                  that is simulator truth a real robot does not have)
// Publishes   rt/mqa/scene_graph   after each joined frame (latest state: a late
//                                  joiner gets the latest graph)
// Each joined frame updates its episode's graph (a new episode id starts a new
// graph), is written to <data_dir>/<database_file> in one transaction, then
// published. At start-up the latest stored graph is loaded and republished, so
// a restarted node continues the episode. All work runs on one WorkQueue; bad
// input is counted in health (CountError with the reason) and ignored.

#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "components/common/config/config.h"
#include "components/common/dds/publisher.h"
#include "components/common/dds/subscriber.h"
#include "components/common/node/component_main.h"
#include "components/common/node/node.h"
#include "components/common/node/work_queue.h"
#include "components/common/scene_graph/detection.h"
#include "components/common/scene_graph/scene_graph.h"
#include "components/graph_store/core/dynamic_graph.h"
#include "components/graph_store/core/graph_db.h"
#include "mqa/msg/ActionResultPubSubTypes.h"
#include "mqa/msg/DetectionsPubSubTypes.h"
#include "mqa/msg/ObservationPubSubTypes.h"
#include "mqa/msg/PushActionPubSubTypes.h"
#include "mqa/msg/SceneGraphPubSubTypes.h"

namespace mqa::graph_store {

struct GraphStoreNodeOptions {
  NodeOptions node;
  DynamicGraphOptions graph;
  // Where the database lives (created when absent). Relative paths are taken
  // from the working directory. Default /tmp/mqa/graph_store: writable on any host.
  std::string data_dir = "/tmp/mqa/graph_store";
  std::string database_file = "graph.sqlite";
  bool fsync_each_step = false;  // synchronous=FULL (survives power loss) instead of NORMAL
  int frame_cache = 8;           // observations and unjoined detections kept
  int episode_cache = 4;         // episodes' dynamic graphs kept in memory

  std::string DatabasePath() const;

  // deploy/graph_store.yaml: `dds:` and `graph_store:` (data_dir, database_file,
  // fsync_each_step, frame_cache, episode_cache, relations, alignment,
  // seen_threshold, push_length_px, push_half_width_px, max_match_distance_px,
  // unassigned_cost, mask_touch_radius_px, mask_depth_step_m).
  static GraphStoreNodeOptions Load(ConfigReader& config, const ComponentArgs& args);
};

class GraphStoreNode : public Node {
 public:
  explicit GraphStoreNode(GraphStoreNodeOptions options);
  ~GraphStoreNode() override;

 private:
  struct Observed {
    graph::DepthMap depth;
    uint64_t action_id = 0;
  };
  using FrameKey = std::pair<std::string, int>;  // (episode, step)

  // All of these run on work_.
  void OnObservation(const mqa::msg::Observation& observation);
  void OnDetections(const mqa::msg::Detections& detections);
  void OnPush(const mqa::msg::PushAction& action);
  void OnResult(const mqa::msg::ActionResult& result);
  // Processes the frame of `key` when its detections and observation are both
  // here (and, with wait_for_push, the push it follows is known); true if it did.
  bool TryJoin(const FrameKey& key, bool wait_for_push);
  void Process(const graph::FrameDetections& frame, const Observed& observed);
  DynamicGraph& GraphOf(const std::string& episode_id);
  void Publish(const graph::SceneGraph& graph);

  GraphStoreNodeOptions options_;
  dds::Publisher<mqa::msg::SceneGraphPubSubType> graph_pub_;
  std::unique_ptr<GraphDb> db_;
  // Oldest first, at most frame_cache each.
  std::deque<std::pair<FrameKey, Observed>> observed_;
  std::deque<std::pair<FrameKey, graph::FrameDetections>> unjoined_;
  std::map<uint64_t, PushCore> pushes_;         // by action id, the last kMaxPushes
  std::map<std::string, DynamicGraph> graphs_;  // at most episode_cache
  std::deque<std::string> episode_order_;       // least recently used first
  WorkQueue work_;
  std::unique_ptr<dds::Subscriber<mqa::msg::ObservationPubSubType>> observation_sub_;
  std::unique_ptr<dds::Subscriber<mqa::msg::DetectionsPubSubType>> detections_sub_;
  std::unique_ptr<dds::Subscriber<mqa::msg::PushActionPubSubType>> push_sub_;
  std::unique_ptr<dds::Subscriber<mqa::msg::ActionResultPubSubType>> result_sub_;
};

// Wire <-> core: the scene graph and detections go through the shared codec
// (components/common/dds/scene_graph_wire.h); the depth image is converted here
// (public for tests): throws std::invalid_argument for anything but a
// consistent 32FC1 image.
graph::DepthMap DepthFromWire(const sensor_msgs::msg::Image& image);

}  // namespace mqa::graph_store
