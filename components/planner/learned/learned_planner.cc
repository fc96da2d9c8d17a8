#include "components/planner/learned/learned_planner.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "components/planner/core/push_geometry.h"

namespace mqa::planner::learned {
namespace {

template <size_t N>
std::array<double, N> LogSoftmax(const std::array<float, N>& a, size_t n = N) {
  double m = -std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < n; ++i) m = std::max(m, double(a[i]));
  double s = 0;
  for (size_t i = 0; i < n; ++i) s += std::exp(a[i] - m);
  std::array<double, N> out{};
  for (size_t i = 0; i < n; ++i) out[i] = a[i] - m - std::log(s);
  return out;
}

// The log-probability of a push under a step's logits: x, y and direction (the stop class left
// out of the direction's softmax).
class PushLogProb {
 public:
  explicit PushLogProb(const StepPrediction& p)
      : lx_(LogSoftmax(p.x)), ly_(LogSoftmax(p.y)), lo_(LogSoftmax(p.direction, kDirections)) {}
  double operator()(int x, int y, int d) const { return lx_[x] + ly_[y] + lo_[d]; }

 private:
  std::array<double, kGridCells> lx_, ly_;
  std::array<double, kDirectionClasses> lo_;
};

}  // namespace

PlannerAction BestPush(const StepPrediction& p,
                       const std::set<std::tuple<int, int, int>>& refused) {
  const PushLogProb log_prob(p);
  PlannerAction best;
  double best_score = -std::numeric_limits<double>::infinity();
  for (int x = 0; x < kGridCells; ++x)
    for (int y = 0; y < kGridCells; ++y)
      for (int d = 0; d < kDirections; ++d) {
        const double s = log_prob(x, y, d);
        if (s > best_score && !refused.count({x, y, d})) {
          best_score = s;
          best = {x, y, d, false};
        }
      }
  return best;
}

PlannerAction BestObjectPush(const StepPrediction& p,
                             const std::set<std::tuple<int, int, int>>& refused,
                             const std::vector<SeenBox>& detected) {
  const PushLogProb log_prob(p);
  std::vector<graph::BoxPx> boxes;
  for (const SeenBox& b : detected) {
    boxes.push_back({static_cast<double>(b.x), static_cast<double>(b.y), static_cast<double>(b.w),
                     static_cast<double>(b.h)});
  }
  // Every candidate of every detected object, scored as BestPush scores a cell.
  PlannerAction best;
  bool found = false;
  double best_score = -std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < boxes.size(); ++i) {
    std::vector<graph::BoxPx> others;
    for (size_t j = 0; j < boxes.size(); ++j)
      if (j != i) others.push_back(boxes[j]);
    for (const planner::PushCandidate& c : planner::CandidatePushes(boxes[i], boxes[i], others)) {
      const int x = c.push.grid_x, y = c.push.grid_y, d = c.push.direction;
      const double s = log_prob(x, y, d);
      if (s > best_score && !refused.count({x, y, d})) {
        best_score = s;
        best = {x, y, d, false};
        found = true;
      }
    }
  }
  return found ? best : BestPush(p, refused);
}

LearnedPlanner::LearnedPlanner(const std::string& model_path, PushChoice push_choice)
    : path_(model_path), push_choice_(push_choice), model_(PlannerModel::Load(model_path)) {}

std::vector<SeenBox> DetectedNow(const graph::SceneGraph& graph) {
  std::vector<SeenBox> out;
  for (const graph::Node& n : graph.nodes) {
    if (!n.visible_now) continue;
    out.push_back({n.category, static_cast<int>(std::lround(n.bbox.x)),
                   static_cast<int>(std::lround(n.bbox.y)), static_cast<int>(std::lround(n.bbox.w)),
                   static_cast<int>(std::lround(n.bbox.h)), n.visible_fraction});
  }
  return out;
}

void LearnedPlanner::Begin(const std::string& question_text, const std::string& a,
                           const std::string& b) {
  session_ = std::make_unique<PlannerSession>(model_, question_text);
  a_ = a;
  b_ = b;
  have_prediction_ = false;
  refused_.clear();
}

std::string_view StopRuleName(StopRule rule) {
  return rule == StopRule::kModel ? "model" : "graph";
}

std::string_view PushChoiceName(PushChoice choice) {
  return choice == PushChoice::kGrid ? "grid" : "objects";
}

PushChoice ParsePushChoice(std::string_view name) {
  if (name == "grid") return PushChoice::kGrid;
  if (name == "objects") return PushChoice::kObjects;
  throw std::invalid_argument("push choice: expected grid or objects, got '" + std::string(name) +
                              "'");
}

StopRule ParseStopRule(std::string_view name) {
  if (name == "model") return StopRule::kModel;
  if (name == "graph") return StopRule::kGraph;
  throw std::invalid_argument("stop rule: expected model or graph, got '" + std::string(name) +
                              "'");
}

LearnedPlan LearnedPlanner::Plan(const cv::Mat& rgb, const cv::Mat& depth_m,
                                 const std::vector<SeenBox>& detected, bool may_stop) {
  if (!session_) throw std::logic_error("LearnedPlanner: Plan before Begin");
  if (!have_prediction_) {
    const PlannerModelConfig& c = model_.config();
    std::vector<float> input = FrameFeatures(rgb, depth_m, c.image_size);
    if (c.question_channels > 0) {
      const std::vector<float> q = QuestionChannels(detected, a_, b_, rgb.cols, c.image_size);
      input.insert(input.end(), q.begin(), q.end());
    }
    prediction_ = session_->Step(input);
    have_prediction_ = true;
    refused_.clear();
  }
  LearnedPlan plan;
  if (may_stop && prediction_.Stop()) {
    plan.stop = true;
    plan.reason = model_.config().encoder + " model predicts stop";
    return plan;
  }
  plan.push = push_choice_ == PushChoice::kObjects ? BestObjectPush(prediction_, refused_, detected)
                                                   : BestPush(prediction_, refused_);
  plan.reason = model_.config().encoder + " model: push (" + std::to_string(plan.push.grid_x) +
                ", " + std::to_string(plan.push.grid_y) + ") dir " +
                std::to_string(plan.push.direction);
  return plan;
}

void LearnedPlanner::Accepted(const PlannerAction& push) {
  if (!session_ || !have_prediction_) throw std::logic_error("LearnedPlanner: nothing planned");
  session_->Commit(push);
  have_prediction_ = false;
}

void LearnedPlanner::Refused(const PlannerAction& push) {
  refused_.insert({push.grid_x, push.grid_y, push.direction});
}

}  // namespace mqa::planner::learned
