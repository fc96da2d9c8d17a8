#pragma once
// QaNode: the QA service on DDS, a thin shell around the parser and the
// answerer (components/qa/core).
//
// Subscribes  rt/mqa/question, rt/mqa/exploration/status, rt/mqa/scene_graph,
//             rt/mqa/health (to know the planner and graph store are running)
// Publishes   rt/mqa/answer (by question id), rt/mqa/exploration/request
//
// Per question: parse (an error is answered at once, status ERROR, before
// anything moves); queue (one question explores at a time; the next ones wait
// in a bounded queue, a full queue answers ERROR "queue full"); check that
// every required component sent health within health_timeout_s (else ERROR
// "<name> is not running"); send an ExplorationRequest for the question's
// episode, or when it names none the latest graph's (waiting up to
// graph_timeout_s for a first graph); wait for the
// ExplorationStatus DONE or FAILED with that question id (FAILED, a required
// component going silent, or exploration_timeout_s -> ERROR with the reason);
// take the latest SceneGraph of the episode with step >= status.step (waiting
// up to graph_timeout_s); answer from it. DDS callbacks only copy and post:
// parsing runs on a WorkQueue, exploration on the worker thread.

#include <chrono>
#include <condition_variable>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "components/common/config/config.h"
#include "components/common/dds/publisher.h"
#include "components/common/dds/subscriber.h"
#include "components/common/node/component_main.h"
#include "components/common/node/node.h"
#include "components/common/node/work_queue.h"
#include "components/qa/core/answerer.h"
#include "components/qa/core/question_parser.h"
#include "components/qa/core/recent_map.h"
#include "mqa/msg/AnswerPubSubTypes.h"
#include "mqa/msg/ComponentHealthPubSubTypes.h"
#include "mqa/msg/ExplorationPubSubTypes.h"
#include "mqa/msg/QuestionPubSubTypes.h"
#include "mqa/msg/SceneGraphPubSubTypes.h"

namespace mqa::qa {

struct QaNodeOptions {
  NodeOptions node;
  std::string vocabulary_path;  // "" = deploy/question_vocabulary.yaml
  std::string catalogue_path;   // "" = the default catalogue ($MQA_CATALOGUE or deploy/)
  int queue_size = 4;           // questions waiting behind the one exploring
  double health_timeout_s = 3.0;
  double exploration_timeout_s = 300.0;
  double graph_timeout_s = 10.0;
  std::vector<std::string> required_components = {"planner", "graph_store"};
  std::string planner;  // ExplorationRequest.planner; "" = the planner's default

  // deploy/qa.yaml: `dds:` and `qa:` (vocabulary, catalogue, queue_size,
  // health_timeout_s, exploration_timeout_s, graph_timeout_s, required_components, planner).
  static QaNodeOptions Load(ConfigReader& config, const ComponentArgs& args);
};

class QaNode : public Node {
 public:
  static constexpr std::size_t kMaxEpisodes = 8;    // episodes whose latest graph is kept
  static constexpr std::size_t kMaxFinished = 256;  // exploration statuses kept for questions

  explicit QaNode(QaNodeOptions options);
  ~QaNode() override;

 private:
  struct Job {
    mqa::msg::Question question;
    questions::Program program;
  };

  void OnQuestion(const mqa::msg::Question& question);  // on front_
  void WorkerLoop();
  mqa::msg::Answer Process(const Job& job);
  void PublishAnswer(const mqa::msg::Answer& answer);
  // The first required component without a health sample in the last
  // health_timeout_s; nullopt when all are there. Caller holds mutex_.
  std::optional<std::string> SilentComponent(std::chrono::steady_clock::time_point now) const;

  QaNodeOptions options_;
  QuestionParser parser_;
  dds::Publisher<mqa::msg::AnswerPubSubType> answer_pub_;
  dds::Publisher<mqa::msg::ExplorationRequestPubSubType> request_pub_;

  std::mutex mutex_;  // guards everything below up to worker_
  std::condition_variable cv_;
  std::deque<Job> queue_;
  bool stopping_ = false;
  // DONE/FAILED by question id, the oldest arrival forgotten first when full.
  RecentMap<mqa::msg::ExplorationStatus> finished_{kMaxFinished};
  // The latest graph of the kMaxEpisodes episodes updated most recently (the latest included).
  RecentMap<mqa::msg::SceneGraph> graphs_{kMaxEpisodes};
  std::string latest_episode_;  // of the latest graph
  std::map<std::string, std::chrono::steady_clock::time_point> last_health_;

  WorkQueue front_;
  std::thread worker_;
  std::unique_ptr<dds::Subscriber<mqa::msg::ComponentHealthPubSubType>> health_sub_;
  std::unique_ptr<dds::Subscriber<mqa::msg::SceneGraphPubSubType>> graph_sub_;
  std::unique_ptr<dds::Subscriber<mqa::msg::ExplorationStatusPubSubType>> status_sub_;
  std::unique_ptr<dds::Subscriber<mqa::msg::QuestionPubSubType>> question_sub_;
};

// An Answer with status ERROR for `question`.
mqa::msg::Answer ErrorAnswer(const mqa::msg::Question& question, const std::string& message);

}  // namespace mqa::qa
