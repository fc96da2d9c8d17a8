#include "components/qa/qa_node.h"

#include <cstdio>

#include "components/common/catalogue/catalogue.h"
#include "components/common/config/deploy_path.h"
#include "components/common/dds/scene_graph_wire.h"
#include "components/common/demand.h"
#include "components/common/log/log.h"

namespace mqa::qa {

namespace {

using Clock = std::chrono::steady_clock;

Clock::duration Seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

std::string FormatSeconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", s);
  return buf;
}

QuestionParser MakeParser(const QaNodeOptions& o) {
  const std::string vocabulary =
      o.vocabulary_path.empty() ? DeployPath("question_vocabulary.yaml") : o.vocabulary_path;
  const std::string catalogue =
      o.catalogue_path.empty() ? sim::DefaultCataloguePath() : o.catalogue_path;
  return QuestionParser(LoadVocabulary(vocabulary, catalogue));
}

}  // namespace

// ---- options -------------------------------------------------------------------

QaNodeOptions QaNodeOptions::Load(ConfigReader& config, const ComponentArgs& args) {
  QaNodeOptions o;
  o.node = NodeOptions::LoadComponent(config, args.domain_id, "qa");
  ConfigReader q = config.Child("qa");
  o.vocabulary_path = q.GetString("vocabulary", "");
  o.catalogue_path = q.GetString("catalogue", "");
  o.queue_size = static_cast<int>(q.GetInt("queue_size", o.queue_size, 0, 1000));
  o.health_timeout_s = q.GetDouble("health_timeout_s", o.health_timeout_s, 0.1, 600.0);
  o.exploration_timeout_s =
      q.GetDouble("exploration_timeout_s", o.exploration_timeout_s, 1.0, 86400.0);
  o.graph_timeout_s = q.GetDouble("graph_timeout_s", o.graph_timeout_s, 0.1, 600.0);
  o.required_components = q.GetStringList("required_components", o.required_components);
  for (const std::string& name : o.required_components) {
    if (name.empty()) q.Fail("required_components", "an empty component name");
  }
  o.planner = q.GetString("planner", "");
  q.Finish();
  return o;
}

// ---- answers -------------------------------------------------------------------

mqa::msg::Answer ErrorAnswer(const mqa::msg::Question& question, const std::string& message) {
  mqa::msg::Answer a;
  a.episode_id(question.episode_id());
  a.question_id(question.question_id());
  a.status(mqa::msg::ANSWER_STATUS_ERROR);
  a.error_message(message);
  a.steps_used(0);
  a.key_node_id(-1);
  return a;
}

// ---- node -----------------------------------------------------------------------

QaNode::QaNode(QaNodeOptions options)
    : Node(options.node),
      options_(std::move(options)),
      parser_(MakeParser(options_)),
      answer_pub_(participant(), dds::topics::kAnswer),
      request_pub_(participant(), dds::topics::kExplorationRequest) {
  worker_ = std::thread([this] { WorkerLoop(); });
  // Callbacks copy, stamp and notify; nothing in them blocks.
  health_sub_ = std::make_unique<dds::Subscriber<mqa::msg::ComponentHealthPubSubType>>(
      participant(), dds::topics::kHealth,
      [this](const mqa::msg::ComponentHealth& h, const dds::ReceiveInfo&) {
        std::lock_guard<std::mutex> lock(mutex_);
        if (h.state() == mqa::msg::HEALTH_STOPPING) {
          last_health_.erase(h.component_name());
        } else {
          last_health_[h.component_name()] = Clock::now();
        }
      });
  graph_sub_ = std::make_unique<dds::Subscriber<mqa::msg::SceneGraphPubSubType>>(
      participant(), dds::topics::kSceneGraph,
      [this](const mqa::msg::SceneGraph& g, const dds::ReceiveInfo&) {
        health().CountIn();
        {
          std::lock_guard<std::mutex> lock(mutex_);
          // Bounded: the episode updated least recently is forgotten first.
          graphs_.Put(g.episode_id(), g);
          latest_episode_ = g.episode_id();
        }
        cv_.notify_all();
      });
  status_sub_ = std::make_unique<dds::Subscriber<mqa::msg::ExplorationStatusPubSubType>>(
      participant(), dds::topics::kExplorationStatus,
      [this](const mqa::msg::ExplorationStatus& s, const dds::ReceiveInfo&) {
        health().CountIn();
        if (s.state() != mqa::msg::EXPLORATION_DONE && s.state() != mqa::msg::EXPLORATION_FAILED) {
          return;
        }
        {
          std::lock_guard<std::mutex> lock(mutex_);
          // Bounded: statuses of questions nobody here asked are forgotten, oldest first.
          finished_.Put(s.question_id(), s);
        }
        cv_.notify_all();
      });
  question_sub_ = std::make_unique<dds::Subscriber<mqa::msg::QuestionPubSubType>>(
      participant(), dds::topics::kQuestion,
      [this](const mqa::msg::Question& q, const dds::ReceiveInfo&) {
        health().CountIn();
        front_.Post([this, q] { OnQuestion(q); });
      });
  health().SetState(HealthState::kOk);
}

QaNode::~QaNode() {
  question_sub_.reset();
  status_sub_.reset();
  graph_sub_.reset();
  health_sub_.reset();
  front_.Stop();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  cv_.notify_all();
  worker_.join();
  StopHealth();
}

// Parse at once; a bad question is answered before anything moves.
void QaNode::OnQuestion(const mqa::msg::Question& question) {
  Job job{question, {}};
  try {
    job.program = parser_.Parse(question.text());
  } catch (const ParseError& e) {
    health().CountError(std::string("question ") + question.question_id() + ": " + e.problem());
    PublishAnswer(ErrorAnswer(question, e.what()));
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    // The front job is the one exploring; queue_size more may wait behind it.
    if (static_cast<int>(queue_.size()) < options_.queue_size + 1) {
      queue_.push_back(std::move(job));
      cv_.notify_all();
      return;
    }
  }
  PublishAnswer(ErrorAnswer(question, "queue full: one question is exploring and " +
                                          std::to_string(options_.queue_size) +
                                          " more are waiting (qa.queue_size); ask again later"));
}

void QaNode::WorkerLoop() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    cv_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
    if (stopping_) break;
    const Job job = queue_.front();
    lock.unlock();
    mqa::msg::Answer answer;
    try {
      answer = Process(job);
    } catch (const std::exception& e) {
      answer = ErrorAnswer(job.question, std::string("internal error: ") + e.what());
    }
    PublishAnswer(answer);
    lock.lock();
    queue_.pop_front();
  }
  // Stopping: what still waits is answered, never dropped.
  std::deque<Job> left;
  left.swap(queue_);
  lock.unlock();
  for (const Job& job : left) {
    PublishAnswer(ErrorAnswer(job.question, "the QA service is stopping"));
  }
}

std::optional<std::string> QaNode::SilentComponent(Clock::time_point now) const {
  for (const std::string& name : options_.required_components) {
    const auto it = last_health_.find(name);
    if (it == last_health_.end() || now - it->second > Seconds(options_.health_timeout_s)) {
      return name;
    }
  }
  return std::nullopt;
}

mqa::msg::Answer QaNode::Process(const Job& job) {
  const mqa::msg::Question& q = job.question;
  const std::string health_timeout = FormatSeconds(options_.health_timeout_s);

  // 1. Every required component is running (waits up to health_timeout_s for a sample).
  std::string episode = q.episode_id();
  {
    std::unique_lock<std::mutex> lock(mutex_);
    std::optional<std::string> silent;
    cv_.wait_until(lock, Clock::now() + Seconds(options_.health_timeout_s), [&] {
      silent = SilentComponent(Clock::now());
      return stopping_ || !silent;
    });
    if (stopping_) return ErrorAnswer(q, "the QA service is stopping");
    if (silent) {
      return ErrorAnswer(q, *silent + " is not running (no health sample on " +
                                std::string(dds::topics::kHealth) + " within " + health_timeout +
                                " s)");
    }
    // No episode named: the latest graph's (waiting for a first graph, which the
    // graph store sends on matching, transient local).
    if (episode.empty()) {
      cv_.wait_for(lock, Seconds(options_.graph_timeout_s),
                   [&] { return stopping_ || !graphs_.empty(); });
      if (stopping_) return ErrorAnswer(q, "the QA service is stopping");
      episode = latest_episode_;
    }
    finished_.Erase(q.question_id());
  }

  // 2. Ask the planner to explore.
  if (!request_pub_.WaitForSubscribers(1, options_.health_timeout_s)) {
    return ErrorAnswer(q, "planner is not running (nobody subscribes to " +
                              std::string(dds::topics::kExplorationRequest) + ")");
  }
  mqa::msg::ExplorationRequest request;
  request.episode_id(episode);
  request.question_id(q.question_id());
  request.program_type(std::string(questions::TypeName(job.program.type)));
  request.arg_a(job.program.a);
  request.arg_b(job.program.b);
  request.text(q.text());
  request.max_steps(q.max_steps());
  request.planner(options_.planner);
  request_pub_.Publish(request);
  health().CountOut();

  // 3. Wait for DONE or FAILED; a required component going silent ends the wait.
  mqa::msg::ExplorationStatus status;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    const Clock::time_point deadline = Clock::now() + Seconds(options_.exploration_timeout_s);
    for (;;) {
      if (stopping_) return ErrorAnswer(q, "the QA service is stopping");
      if (auto finished = finished_.Take(q.question_id())) {
        status = std::move(*finished);
        break;
      }
      const Clock::time_point now = Clock::now();
      if (const auto silent = SilentComponent(now)) {
        return ErrorAnswer(q, *silent + " is not running (no health sample for " + health_timeout +
                                  " s while exploring)");
      }
      if (now > deadline) {
        return ErrorAnswer(q, "exploration timed out after " +
                                  FormatSeconds(options_.exploration_timeout_s) +
                                  " s without DONE or FAILED from the planner");
      }
      cv_.wait_for(lock, std::chrono::milliseconds(50));
    }
  }
  if (status.state() == mqa::msg::EXPLORATION_FAILED) {
    mqa::msg::Answer a = ErrorAnswer(q, "exploration failed: " + status.reason());
    a.steps_used(status.pushes_used());
    return a;
  }
  if (!status.episode_id().empty()) episode = status.episode_id();

  // 4. The latest graph of the episode at or after the status step.
  mqa::msg::SceneGraph wire;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    auto ready = [&] {
      const std::string& key = episode.empty() ? latest_episode_ : episode;
      const mqa::msg::SceneGraph* graph = graphs_.Find(key);
      return graph != nullptr && graph->step() >= status.step();
    };
    if (!cv_.wait_for(lock, Seconds(options_.graph_timeout_s),
                      [&] { return stopping_ || ready(); }) ||
        stopping_) {
      if (stopping_) return ErrorAnswer(q, "the QA service is stopping");
      const mqa::msg::SceneGraph* latest =
          graphs_.Find(episode.empty() ? latest_episode_ : episode);
      return ErrorAnswer(
          q, "no scene graph of episode '" + episode +
                 "' at step >= " + std::to_string(status.step()) + " within " +
                 FormatSeconds(options_.graph_timeout_s) + " s (" +
                 (latest == nullptr ? std::string("none received; is graph_store running?")
                                    : "latest at step " + std::to_string(latest->step())) +
                 ")");
    }
    const mqa::msg::SceneGraph* ready_graph =
        graphs_.Find(episode.empty() ? latest_episode_ : episode);
    MQA_DEMAND(ready_graph != nullptr);  // ready() saw it under this lock
    wire = *ready_graph;
  }

  // 5. Answer from the graph.
  graph::SceneGraph graph;
  try {
    graph = dds::FromWire(wire);
  } catch (const std::invalid_argument& e) {
    return ErrorAnswer(q, "the scene graph of episode '" + wire.episode_id() + "' step " +
                              std::to_string(wire.step()) + " is invalid: " + e.what());
  }
  const AnswerResult r = AnswerQuestion(job.program, graph);
  mqa::msg::Answer a;
  a.episode_id(wire.episode_id());
  a.question_id(q.question_id());
  a.status(mqa::msg::ANSWER_STATUS_OK);
  a.question_type(std::string(questions::TypeName(job.program.type)));
  a.answer_text(r.answer);
  a.steps_used(status.pushes_used());
  a.evidence_object_ids(std::vector<int32_t>(r.evidence_ids.begin(), r.evidence_ids.end()));
  a.program(job.program.Key());
  a.graph_step(static_cast<uint32_t>(r.graph_step));
  a.note(r.note);
  a.exist_checked(r.exist_by_bfs.has_value() && r.exist_by_lookup.has_value());
  a.exist_by_bfs(r.exist_by_bfs.value_or(false));
  a.exist_by_lookup(r.exist_by_lookup.value_or(false));
  a.key_node_id(a.exist_checked() ? r.key_node_id : -1);
  Log().info("{} {} -> {} (graph step {}, {} pushes){}{}", q.question_id(), job.program.Key(),
             r.answer, r.graph_step, status.pushes_used(), r.note.empty() ? "" : "; ", r.note);
  return a;
}

void QaNode::PublishAnswer(const mqa::msg::Answer& answer) {
  answer_pub_.Publish(answer);
  health().CountOut();
  if (answer.status() != mqa::msg::ANSWER_STATUS_OK) {
    Log().warn("{}: ERROR {}", answer.question_id(), answer.error_message());
  }
}

}  // namespace mqa::qa
