#pragma once
// The learned planner as the planner node uses it, without DDS or torch headers: one
// exploration = Begin(question text), then per settled frame Plan(rgb, depth) -> push or stop;
// Accepted(push) after the driver accepted it (the next step's last action), Refused(push)
// after it refused it (Plan on the same frame then proposes the best push not refused yet).
// Its inputs are the frame, the question text and its own previous actions, and for a model
// with question channels the objects the perception detected in the frame (the scene graph's
// nodes detected now): never the truth.

#include <memory>
#include <set>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include <opencv2/core.hpp>

#include "components/common/scene_graph/scene_graph.h"
#include "components/planner/learned/planner_model.h"

namespace mqa::planner::learned {

// Who decides when to stop: the model's stop class (`model`, the paper's learner), or the
// `graph` planner's evidence rule on the estimated scene graph (`graph`: the learner only chooses
// where to push, and the stop class is ignored).
enum class StopRule { kModel, kGraph };
std::string_view StopRuleName(StopRule rule);   // "model", "graph"
StopRule ParseStopRule(std::string_view name);  // throws std::invalid_argument
inline const std::vector<std::string> kStopRuleNames = {"model", "graph"};

// Where the learned planner may push. `grid` (the paper's decoder): the best of every start cell
// and direction by the sum of the x, y and direction log-probabilities. `objects`: the best by
// the same sum among the pushes the push geometry (components/planner/core/push_geometry.h)
// proposes for the objects detected in the frame, each moving one object off its own box: the
// learner still chooses which object and which way, but every push it can choose moves something
// (the grid when nothing is detected).
enum class PushChoice { kGrid, kObjects };
std::string_view PushChoiceName(PushChoice choice);  // "grid", "objects"
PushChoice ParsePushChoice(std::string_view name);   // throws std::invalid_argument
inline const std::vector<std::string> kPushChoiceNames = {"grid", "objects"};

struct LearnedPlan {
  bool stop = false;
  PlannerAction push;  // when !stop
  std::string reason;
};

class LearnedPlanner {
 public:
  // Throws std::runtime_error naming the file (PlannerModel::Load).
  explicit LearnedPlanner(const std::string& model_path,
                          PushChoice push_choice = PushChoice::kGrid);

  const PlannerModel& model() const { return model_; }
  const std::string& model_path() const { return path_; }
  PushChoice push_choice() const { return push_choice_; }

  // `a`, `b`: the parsed program's arguments (b empty unless SPATIAL_YESNO).
  void Begin(const std::string& question_text, const std::string& a = "",
             const std::string& b = "");
  // rgb: CV_8UC3 RGB; depth: CV_32FC1 metres; `detected`: what the perception detected in this
  // frame (read only by a model with question channels). Calling it again before Accepted()
  // re-plans the same frame (after a refusal) without running the model again.
  // With `may_stop` false the stop class is ignored: the best push is proposed (StopRule::kGraph).
  LearnedPlan Plan(const cv::Mat& rgb, const cv::Mat& depth_m,
                   const std::vector<SeenBox>& detected = {}, bool may_stop = true);
  void Accepted(const PlannerAction& push);
  void Refused(const PlannerAction& push);

 private:
  std::string path_;
  PushChoice push_choice_;
  std::string a_, b_;
  PlannerModel model_;
  std::unique_ptr<PlannerSession> session_;
  bool have_prediction_ = false;
  StepPrediction prediction_;
  std::set<std::tuple<int, int, int>> refused_;  // on the current frame
};

// The nodes of `graph` detected in its frame (visible_now), as the learner's boxes.
std::vector<SeenBox> DetectedNow(const graph::SceneGraph& graph);

// The best push of a step's logits (sum of the x, y and direction log-probabilities over the
// eight directions) that is not in `refused`.
PlannerAction BestPush(const StepPrediction& p, const std::set<std::tuple<int, int, int>>& refused);
// PushChoice::kObjects: the best of the push geometry's candidates for the `detected` boxes (each
// pushed off its own box, the others as obstacles) that is not in `refused`; BestPush when there
// is none.
PlannerAction BestObjectPush(const StepPrediction& p,
                             const std::set<std::tuple<int, int, int>>& refused,
                             const std::vector<SeenBox>& detected);

}  // namespace mqa::planner::learned
