#include "components/planner/planner_node.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstring>

#include "components/common/config/deploy_path.h"
#include "components/common/dds/conversions.h"
#include "components/common/dds/scene_graph_wire.h"
#include "components/common/log/log.h"
#include "components/common/torch/torch_threads.h"

namespace mqa::planner {

namespace {
using Clock = std::chrono::steady_clock;

Clock::duration Seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

bool IsLearned(const std::string& planner) {
  return std::find(learned::kEncoderNames.begin(), learned::kEncoderNames.end(), planner) !=
         learned::kEncoderNames.end();
}

// The packed pixels of a validated image as a cv::Mat of `type` (a copy).
cv::Mat ImageToMat(const sensor_msgs::msg::Image& image, const std::string& encoding, int type,
                   const std::string& field) {
  if (image.encoding() != encoding)
    throw std::invalid_argument(field + ": encoding '" + image.encoding() + "', expected " +
                                encoding);
  dds::ValidateImage(image);
  if (image.is_bigendian() != 0) throw std::invalid_argument(field + ": big-endian data");
  cv::Mat m(static_cast<int>(image.height()), static_cast<int>(image.width()), type);
  const size_t row = m.cols * m.elemSize();
  for (int v = 0; v < m.rows; ++v)
    std::memcpy(m.ptr(v), image.data().data() + static_cast<size_t>(v) * image.step(), row);
  return m;
}
}  // namespace

// ---- options -------------------------------------------------------------------

PlannerNodeOptions PlannerNodeOptions::Load(ConfigReader& config, const ComponentArgs& args) {
  PlannerNodeOptions o;
  o.node = NodeOptions::LoadComponent(config, args.domain_id, "planner");
  ConfigReader p = config.Child("planner");
  o.default_planner = p.GetChoice("default", kPlannerNames, o.default_planner);
  const std::string model = p.GetString("model", "models/planner_gru.pt");
  o.model_path = model.empty() || model.front() == '/' ? model : DeployPath(model);
  o.threads = static_cast<int>(p.GetInt("threads", o.threads, 1, 64));
  o.learned_stop = learned::ParseStopRule(p.GetChoice(
      "learned_stop", learned::kStopRuleNames, std::string(learned::StopRuleName(o.learned_stop))));
  o.learned_push =
      learned::ParsePushChoice(p.GetChoice("learned_push", learned::kPushChoiceNames,
                                           std::string(learned::PushChoiceName(o.learned_push))));
  o.graph.seen_threshold = p.GetDouble("seen_threshold", o.graph.seen_threshold, 0.01, 1.0);
  o.graph.min_explore_area_px =
      p.GetDouble("min_explore_area_px", o.graph.min_explore_area_px, 0.0, 224.0 * 224.0);
  o.graph_timeout_s = p.GetDouble("graph_timeout_s", o.graph_timeout_s, 0.1, 3600.0);
  o.result_timeout_s = p.GetDouble("result_timeout_s", o.result_timeout_s, 0.1, 3600.0);
  o.health_timeout_s = p.GetDouble("health_timeout_s", o.health_timeout_s, 0.1, 600.0);
  o.max_rejections = static_cast<int>(p.GetInt("max_rejections", o.max_rejections, 0, 1000));
  o.queue_size = static_cast<int>(p.GetInt("queue_size", o.queue_size, 0, 1000));
  o.required_components = p.GetStringList("required_components", o.required_components);
  p.Finish();
  return o;
}

// ---- node -----------------------------------------------------------------------

PlannerNode::PlannerNode(PlannerNodeOptions options)
    : Node(options.node),
      options_(std::move(options)),
      push_pub_(participant(), dds::topics::kPushAction),
      status_pub_(participant(), dds::topics::kExplorationStatus),
      // Action ids unique across planner restarts and hosts sharing a domain.
      next_action_id_((static_cast<uint64_t>(getpid()) << 32) + 1) {
  // A silent component counts from start-up, not from the epoch.
  const auto now = Clock::now();
  for (const auto& name : options_.required_components) last_health_[name] = now;
  // The learned planner's weights: a learned default needs them (no start without), else a
  // missing file only refuses the learned planners' requests, naming it.
  if (options_.model_path.empty()) {
    learned_error_ = "no model file configured (planner.model)";
  } else {
    try {
      SetTorchThreads(options_.threads);
      learned_ =
          std::make_unique<learned::LearnedPlanner>(options_.model_path, options_.learned_push);
    } catch (const std::exception& e) {
      learned_error_ = e.what();
    }
  }
  if (IsLearned(options_.default_planner)) {
    if (const std::string why = LearnedUnavailable(options_.default_planner); !why.empty())
      throw std::runtime_error("default planner " + why);
  }
  worker_ = std::thread([this] { WorkerLoop(); });

  // Callbacks only store samples and wake the worker.
  graph_sub_ = std::make_unique<dds::Subscriber<mqa::msg::SceneGraphPubSubType>>(
      participant(), dds::topics::kSceneGraph,
      [this](const mqa::msg::SceneGraph& w, const dds::ReceiveInfo&) {
        health().CountIn();
        try {
          graph::SceneGraph g = dds::FromWire(w);
          std::lock_guard<std::mutex> lock(mutex_);
          auto& slot = graphs_[g.episode_id];
          if (g.step >= slot.step || slot.episode_id.empty()) slot = std::move(g);
          latest_episode_ = w.episode_id();
        } catch (const std::exception& e) {
          health().CountError(std::string("scene graph: ") + e.what());
          return;
        }
        cv_.notify_all();
      });
  result_sub_ = std::make_unique<dds::Subscriber<mqa::msg::ActionResultPubSubType>>(
      participant(), dds::topics::kActionResult,
      [this](const mqa::msg::ActionResult& r, const dds::ReceiveInfo&) {
        health().CountIn();
        {
          std::lock_guard<std::mutex> lock(mutex_);
          results_[r.action_id()] = r;
        }
        cv_.notify_all();
      });
  health_sub_ = std::make_unique<dds::Subscriber<mqa::msg::ComponentHealthPubSubType>>(
      participant(), dds::topics::kHealth,
      [this](const mqa::msg::ComponentHealth& h, const dds::ReceiveInfo&) {
        std::lock_guard<std::mutex> lock(mutex_);
        if (h.state() == mqa::msg::HEALTH_STOPPING) {
          last_health_[h.component_name()] = Clock::time_point{};
        } else {
          last_health_[h.component_name()] = Clock::now();
        }
      });
  if (learned_) {
    observation_sub_ = std::make_unique<dds::Subscriber<mqa::msg::ObservationPubSubType>>(
        participant(), dds::topics::kObservation,
        [this](const mqa::msg::Observation& w, const dds::ReceiveInfo&) {
          health().CountIn();
          try {
            Frame f{ImageToMat(w.color(), "rgb8", CV_8UC3, "observation.color"),
                    ImageToMat(w.depth(), "32FC1", CV_32FC1, "observation.depth")};
            std::lock_guard<std::mutex> lock(mutex_);
            frames_[{w.episode_id(), static_cast<int>(w.step())}] = std::move(f);
            while (frames_.size() > 8) frames_.erase(frames_.begin());
          } catch (const std::exception& e) {
            health().CountError(std::string("observation: ") + e.what());
            return;
          }
          cv_.notify_all();
        });
  }
  request_sub_ = std::make_unique<dds::Subscriber<mqa::msg::ExplorationRequestPubSubType>>(
      participant(), dds::topics::kExplorationRequest,
      [this](const mqa::msg::ExplorationRequest& r, const dds::ReceiveInfo&) {
        health().CountIn();
        bool refused = false, queued = false;
        {
          std::lock_guard<std::mutex> lock(mutex_);
          if (static_cast<int>(queue_.size()) >= options_.queue_size && busy_) {
            refused = true;
          } else {
            queued = busy_ || !queue_.empty();
            queue_.push_back({r});
          }
        }
        if (refused) {
          PublishStatus(r, mqa::msg::EXPLORATION_FAILED,
                        "queue full: " + std::to_string(options_.queue_size) +
                            " explorations waiting; ask again later",
                        0, 0, r.planner());
        } else if (queued) {
          PublishStatus(r, mqa::msg::EXPLORATION_QUEUED, "waiting for the exploration in hand", 0,
                        0, r.planner());
        }
        cv_.notify_all();
      });
  health().SetState(HealthState::kOk);
}

PlannerNode::~PlannerNode() {
  request_sub_.reset();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  cv_.notify_all();
  worker_.join();
  graph_sub_.reset();
  result_sub_.reset();
  health_sub_.reset();
  observation_sub_.reset();
  StopHealth();
}

void PlannerNode::WorkerLoop() {
  for (;;) {
    Request request;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      cv_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
      if (stopping_) return;
      request = std::move(queue_.front());
      queue_.pop_front();
      busy_ = true;
    }
    const std::string planner =
        request.wire.planner().empty() ? options_.default_planner : request.wire.planner();
    // Statuses are volatile: give the asker's reader a moment to match before the first one
    // (a fast answer, e.g. max_steps 0, could otherwise go out before discovery finished).
    status_pub_.WaitForSubscribers(1, 2.0);
    Outcome outcome;
    try {
      outcome = Explore(request.wire, planner);
    } catch (const std::exception& e) {
      outcome = {mqa::msg::EXPLORATION_FAILED, e.what(), 0, 0};
    }
    PublishStatus(request.wire, outcome.state, outcome.reason, outcome.step, outcome.pushes,
                  planner);
    if (outcome.state == mqa::msg::EXPLORATION_FAILED) health().CountError(outcome.reason);
    std::lock_guard<std::mutex> lock(mutex_);
    busy_ = false;
  }
}

PlannerNode::Outcome PlannerNode::Explore(const mqa::msg::ExplorationRequest& request,
                                          const std::string& planner) {
  // Validate the request before anything moves.
  if (std::find(kPlannerNames.begin(), kPlannerNames.end(), planner) == kPlannerNames.end()) {
    return {mqa::msg::EXPLORATION_FAILED,
            "unknown planner '" + planner + "' (known: graph, none, gru, lstm, rnn, transformer)",
            0, 0};
  }
  if (IsLearned(planner)) {
    if (const std::string why = LearnedUnavailable(planner); !why.empty())
      return {mqa::msg::EXPLORATION_FAILED, why, 0, 0};
    if (request.text().empty())
      return {mqa::msg::EXPLORATION_FAILED,
              "planner '" + planner + "' reads the question text, and the request has none", 0, 0};
  }
  questions::Program program;
  try {
    program.type = questions::ParseTypeName(request.program_type());
  } catch (const std::exception& e) {
    return {mqa::msg::EXPLORATION_FAILED, std::string("bad program: ") + e.what(), 0, 0};
  }
  program.a = request.arg_a();
  program.b = request.arg_b();
  if (program.a.empty() ||
      (program.type == questions::QuestionType::kSpatialYesNo && program.b.empty())) {
    return {mqa::msg::EXPLORATION_FAILED,
            "bad program: " + request.program_type() + " needs " +
                (program.type == questions::QuestionType::kSpatialYesNo ? "two categories"
                                                                        : "a category"),
            0, 0};
  }
  std::string episode = request.episode_id();
  if (episode.empty()) {
    std::lock_guard<std::mutex> lock(mutex_);
    episode = latest_episode_;
  }
  std::optional<graph::SceneGraph> g = WaitForGraph(episode, 0, options_.graph_timeout_s);
  if (!g) {
    return {mqa::msg::EXPLORATION_FAILED,
            "no scene graph for episode '" + episode + "' within " +
                std::to_string(options_.graph_timeout_s) +
                " s (are the sim, perception and graph_store running?)",
            0, 0};
  }
  episode = g->episode_id;
  Outcome out{mqa::msg::EXPLORATION_DONE, "", static_cast<uint32_t>(g->step), 0};
  if (request.max_steps() == 0) {
    out.reason = "max_steps is 0: answering from the current frame";
    return out;
  }
  PublishStatus(request, mqa::msg::EXPLORATION_EXPLORING, "exploring", out.step, 0, planner);

  PlannerMemory memory;
  int rejections = 0;
  if (IsLearned(planner)) learned_->Begin(request.text(), program.a, program.b);
  while (out.pushes < request.max_steps()) {
    // Decide on the graph of the current step.
    PlanStep plan;
    if (planner == "none") {
      plan.stop = true;
      plan.reason = "planner 'none' never pushes";
    } else if (IsLearned(planner)) {
      const std::optional<Frame> frame = WaitForFrame(episode, g->step, options_.graph_timeout_s);
      if (!frame) {
        return {mqa::msg::EXPLORATION_FAILED,
                "no observation for step " + std::to_string(g->step) + " of episode '" + episode +
                    "' within " + std::to_string(options_.graph_timeout_s) + " s",
                out.step, out.pushes};
      }
      // With the graph stop rule the evidence rule on the estimated graph says when to stop.
      const bool graph_stop = options_.learned_stop == learned::StopRule::kGraph;
      const PlanStep evidence =
          graph_stop ? PlanGraphStep(program, *g, memory, options_.graph) : PlanStep{};
      const learned::LearnedPlan lp =
          evidence.stop
              ? learned::LearnedPlan{true, {}, {}}
              : learned_->Plan(frame->rgb, frame->depth_m, learned::DetectedNow(*g), !graph_stop);
      plan.stop = lp.stop;
      plan.reason = evidence.stop ? "graph evidence rule: " + evidence.reason : lp.reason;
      plan.push.grid_x = lp.push.grid_x;
      plan.push.grid_y = lp.push.grid_y;
      plan.push.direction = lp.push.direction;
    } else {
      plan = PlanGraphStep(program, *g, memory, options_.graph);
    }
    if (plan.stop) {
      out.reason = "stopped: " + plan.reason;
      return out;
    }
    if (const std::string missing = MissingComponent(); !missing.empty()) {
      return {mqa::msg::EXPLORATION_FAILED,
              missing + " is not running (no health for " +
                  std::to_string(options_.health_timeout_s) + " s)",
              out.step, out.pushes};
    }

    // Push, and wait for the driver's answer (or its disappearance).
    mqa::msg::PushAction action;
    action.episode_id(episode);
    action.step(static_cast<uint32_t>(g->step + 1));
    uint64_t action_id;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      action_id = next_action_id_++;
    }
    action.action_id(action_id);
    action.grid_x(plan.push.grid_x);
    action.grid_y(plan.push.grid_y);
    action.direction(plan.push.direction);
    Log().info("{} step {}: push ({}, {}) dir {}: {}", episode, g->step, plan.push.grid_x,
               plan.push.grid_y, plan.push.direction, plan.reason);
    push_pub_.Publish(action);
    health().CountOut();
    std::optional<mqa::msg::ActionResult> result;
    std::string missing;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      const auto deadline = Clock::now() + Seconds(options_.result_timeout_s);
      while (!stopping_ && Clock::now() < deadline) {
        if (auto it = results_.find(action_id); it != results_.end()) {
          result = it->second;
          results_.erase(it);
          break;
        }
        lock.unlock();
        missing = MissingComponent();
        lock.lock();
        if (!missing.empty()) break;
        cv_.wait_for(lock, std::chrono::milliseconds(100));
      }
    }
    if (!result) {
      return {mqa::msg::EXPLORATION_FAILED,
              !missing.empty() ? missing + " disappeared while a push was in flight"
                               : "no result for push " + std::to_string(action_id) + " within " +
                                     std::to_string(options_.result_timeout_s) + " s",
              out.step, out.pushes};
    }
    if (!result->accepted()) {
      // A refused push costs no step; never propose it again.
      memory.failed.insert({plan.pushed_node, plan.push.direction});
      if (IsLearned(planner))
        learned_->Refused({plan.push.grid_x, plan.push.grid_y, plan.push.direction, false});
      if (++rejections > options_.max_rejections) {
        out.reason = "stopped: " + std::to_string(rejections) +
                     " pushes refused (last: " + result->reason() + ")";
        return out;
      }
      continue;
    }
    memory.pushed.insert(plan.pushed_node);
    if (IsLearned(planner))
      learned_->Accepted({plan.push.grid_x, plan.push.grid_y, plan.push.direction, false});
    ++out.pushes;

    // The graph of the step this push produced.
    g = WaitForGraph(episode, static_cast<int>(action.step()), options_.graph_timeout_s);
    if (!g) {
      return {mqa::msg::EXPLORATION_FAILED,
              "no scene graph for step " + std::to_string(action.step()) + " within " +
                  std::to_string(options_.graph_timeout_s) + " s after the push",
              out.step, out.pushes};
    }
    out.step = static_cast<uint32_t>(g->step);
    // The learned planner does not know which node it pushed: what the graph shows moved.
    if (IsLearned(planner)) {
      for (int id : MovedAt(*g, g->step)) memory.pushed.insert(id);
    }
    PublishStatus(request, mqa::msg::EXPLORATION_EXPLORING, plan.reason, out.step, out.pushes,
                  planner);
  }
  out.reason = "max_steps reached (" + std::to_string(request.max_steps()) + " pushes)";
  return out;
}

std::optional<graph::SceneGraph> PlannerNode::WaitForGraph(const std::string& episode, int min_step,
                                                           double timeout_s) {
  std::unique_lock<std::mutex> lock(mutex_);
  std::optional<graph::SceneGraph> found;
  cv_.wait_for(lock, Seconds(timeout_s), [&] {
    if (stopping_) return true;
    const std::string& e = episode.empty() ? latest_episode_ : episode;
    auto it = graphs_.find(e);
    if (it == graphs_.end() || it->second.step < min_step) return false;
    found = it->second;
    return true;
  });
  return found;
}

std::optional<PlannerNode::Frame> PlannerNode::WaitForFrame(const std::string& episode, int step,
                                                            double timeout_s) {
  std::unique_lock<std::mutex> lock(mutex_);
  std::optional<Frame> found;
  cv_.wait_for(lock, Seconds(timeout_s), [&] {
    if (stopping_) return true;
    auto it = frames_.find({episode, step});
    if (it == frames_.end()) return false;
    found = it->second;
    return true;
  });
  return found;
}

std::string PlannerNode::LearnedUnavailable(const std::string& planner) const {
  if (!learned_) return "'" + planner + "' is not available: " + learned_error_;
  const std::string& encoder = learned_->model().config().encoder;
  if (encoder != planner)
    return "'" + planner + "' is not available: the model file '" + learned_->model_path() +
           "' holds a " + encoder + " planner";
  return "";
}

std::string PlannerNode::MissingComponent() {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto now = Clock::now();
  for (const auto& name : options_.required_components) {
    auto it = last_health_.find(name);
    if (it == last_health_.end() || now - it->second > Seconds(options_.health_timeout_s)) {
      return name;
    }
  }
  return "";
}

void PlannerNode::PublishStatus(const mqa::msg::ExplorationRequest& request, uint8_t state,
                                const std::string& reason, uint32_t step, uint32_t pushes,
                                const std::string& planner) {
  mqa::msg::ExplorationStatus s;
  s.episode_id(request.episode_id());
  s.question_id(request.question_id());
  s.step(step);
  s.state(state);
  s.reason(reason);
  s.pushes_used(pushes);
  s.planner(planner.empty() ? options_.default_planner : planner);
  status_pub_.Publish(s);
  health().CountOut();
}

}  // namespace mqa::planner
