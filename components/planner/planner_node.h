#pragma once
// PlannerNode: the manipulation planner on DDS.
//
// Subscribes  rt/mqa/exploration/request (from the QA service), rt/mqa/scene_graph (the
//             estimated dynamic graph, by episode and step), rt/mqa/action_result,
//             rt/mqa/health (is the driver still there?)
// Publishes   rt/mqa/push_action, rt/mqa/exploration/status
//
// One exploration at a time, on the node's worker thread: graph of the current step ->
// plan -> push -> wait for the driver's result -> wait for the graph of the step the push
// produced -> plan again, until the planner stops or max_steps pushes were made (DONE), or
// something it needs is gone (FAILED with the reason). A refused push costs no step; it is
// remembered and not proposed again (at most max_rejections per exploration). A request
// that arrives while one runs is queued (status QUEUED) up to queue_size, else refused
// (FAILED "queue full"); none is dropped silently. The planner never reads the simulator's
// truth (not the ground-truth topics, not ActionResult.objects_moved).
//
// Planners: `graph` (reads the scene graph), `none`, and the learned planner under its
// encoder's name (`gru`, `lstm`, `rnn`, `transformer`: components/planner/learned), which reads
// the settled frame of each step (rt/mqa/observation), the question text and its own previous
// pushes. Its weights come from planner.model; a request for a learned planner whose model
// is missing or of another encoder is FAILED naming the file (a learned default exits at
// start-up instead).

#include <chrono>
#include <condition_variable>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "components/common/config/config.h"
#include "components/common/dds/publisher.h"
#include "components/common/dds/subscriber.h"
#include "components/common/node/component_main.h"
#include "components/common/node/node.h"
#include "components/common/scene_graph/scene_graph.h"
#include "components/planner/core/graph_planner.h"
#include "components/planner/learned/learned_planner.h"
#include "mqa/msg/ActionResultPubSubTypes.h"
#include "mqa/msg/ComponentHealthPubSubTypes.h"
#include "mqa/msg/ExplorationPubSubTypes.h"
#include "mqa/msg/ObservationPubSubTypes.h"
#include "mqa/msg/PushActionPubSubTypes.h"
#include "mqa/msg/SceneGraphPubSubTypes.h"

namespace mqa::planner {

struct PlannerNodeOptions {
  NodeOptions node;
  std::string default_planner = "graph";  // graph | none | gru | lstm | rnn | transformer
  GraphPlannerOptions graph;
  std::string model_path;  // the learned planner's weights ("" = none)
  int threads = 1;         // torch threads of the learned planner
  // Who stops the learned planner: its stop class, or the graph planner's evidence rule.
  learned::StopRule learned_stop = learned::StopRule::kModel;
  // Where the learned planner may push: the whole grid, or the detected objects' pushes.
  learned::PushChoice learned_push = learned::PushChoice::kGrid;
  double graph_timeout_s = 60.0;    // wait for the scene graph of a step
  double result_timeout_s = 120.0;  // wait for the driver's ActionResult
  double health_timeout_s = 3.0;    // a required component silent this long is gone
  int max_rejections = 8;
  int queue_size = 4;
  std::vector<std::string> required_components = {"ur_driver"};

  // deploy/planner.yaml: `dds:` and `planner:` (default, model (relative: under deploy/),
  // threads, learned_stop, learned_push, seen_threshold, min_explore_area_px, graph_timeout_s,
  // result_timeout_s, health_timeout_s, max_rejections, queue_size, required_components).
  static PlannerNodeOptions Load(ConfigReader& config, const ComponentArgs& args);
};

// The planners the node knows.
inline const std::vector<std::string> kPlannerNames = {"graph", "none", "gru",
                                                       "lstm",  "rnn",  "transformer"};

class PlannerNode : public Node {
 public:
  explicit PlannerNode(PlannerNodeOptions options);
  ~PlannerNode() override;

 private:
  struct Request {
    mqa::msg::ExplorationRequest wire;
  };
  struct Outcome {
    uint8_t state = 0;
    std::string reason;
    uint32_t step = 0;
    uint32_t pushes = 0;
  };

  void WorkerLoop();
  Outcome Explore(const mqa::msg::ExplorationRequest& request, const std::string& planner);
  void PublishStatus(const mqa::msg::ExplorationRequest& request, uint8_t state,
                     const std::string& reason, uint32_t step, uint32_t pushes,
                     const std::string& planner);
  // The latest graph of `episode` with step >= min_step, waiting up to timeout; nullopt
  // when none came (or the node stops).
  std::optional<graph::SceneGraph> WaitForGraph(const std::string& episode, int min_step,
                                                double timeout_s);
  // The name of a required component that has gone silent, or "".
  std::string MissingComponent();
  // The settled frame of (episode, step) for the learned planner, waiting up to timeout.
  struct Frame {
    cv::Mat rgb, depth_m;
  };
  std::optional<Frame> WaitForFrame(const std::string& episode, int step, double timeout_s);
  // "" when `planner` can run, else why not.
  std::string LearnedUnavailable(const std::string& planner) const;

  PlannerNodeOptions options_;
  dds::Publisher<mqa::msg::PushActionPubSubType> push_pub_;
  dds::Publisher<mqa::msg::ExplorationStatusPubSubType> status_pub_;

  std::mutex mutex_;
  std::condition_variable cv_;
  bool stopping_ = false;
  std::deque<Request> queue_;
  bool busy_ = false;
  std::map<std::string, graph::SceneGraph> graphs_;  // latest per episode
  std::string latest_episode_;
  std::map<uint64_t, mqa::msg::ActionResult> results_;
  std::map<std::string, std::chrono::steady_clock::time_point> last_health_;
  uint64_t next_action_id_;
  std::unique_ptr<learned::LearnedPlanner> learned_;     // worker thread only
  std::string learned_error_;                            // why learned_ is null
  std::map<std::pair<std::string, int>, Frame> frames_;  // the last few (episode, step)

  std::thread worker_;
  std::unique_ptr<dds::Subscriber<mqa::msg::ExplorationRequestPubSubType>> request_sub_;
  std::unique_ptr<dds::Subscriber<mqa::msg::SceneGraphPubSubType>> graph_sub_;
  std::unique_ptr<dds::Subscriber<mqa::msg::ActionResultPubSubType>> result_sub_;
  std::unique_ptr<dds::Subscriber<mqa::msg::ComponentHealthPubSubType>> health_sub_;
  std::unique_ptr<dds::Subscriber<mqa::msg::ObservationPubSubType>> observation_sub_;
};

}  // namespace mqa::planner
