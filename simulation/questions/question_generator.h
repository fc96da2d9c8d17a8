#pragma once
// Balanced question generation for one scene.
//
// Candidates: every well-posed program on the scene (IsWellPosed): EXIST and
// COUNT about every category with a noun (absent ones included), SPATIAL_YESNO
// about (A, B) with B present once, SPATIAL_WHAT about A present once.
//
// Balance (as the entropy filtering of EmbodiedQA / CLEVR): answers are
// counted per family (EXIST:<A>, COUNT:<A>, COUNT, SPATIAL_YESNO, SPATIAL_YESNO:<A>,
// SPATIAL_WHAT); a candidate is rejected when, once added, its answer would
// hold more than `max_share_yesno` (yes/no families) or `max_share_open`
// (COUNT:<A> does not count; COUNT and SPATIAL_WHAT families) of its family,
// once the family has `min_family_count` questions. Survivors are drawn with
// weight 1 / (1 + n(family, answer))^2, so rare answers are preferred. When all
// candidates of a type are rejected the type is skipped for this question
// (falling back to the least unbalanced candidate if every type is).
//
// Hidden objects: an EXIST question whose answer is "yes" but whose every instance is
// hidden in the first frame (visible fraction below `seen_threshold`) is the one that
// needs a push. Drawn by weight alone such questions are rare (a scene has few fully
// hidden categories), so when an EXIST "yes" is drawn and the pool holds hidden ones, it is
// replaced with probability `hidden_exist_share` by one of those (drawn by weight). Answer
// balance is unchanged: a yes is only ever replaced by another (non-rejected) yes.
//
// Types rotate over EXIST, COUNT, SPATIAL_YESNO, SPATIAL_WHAT from a random
// offset, so each scene gets a spread of types. No program is asked twice in
// a scene. Determinism: the result depends only on (truth, templates, the
// BalanceState passed in, the rng), never on the order other scenes were made.

#include <map>
#include <string>
#include <vector>

#include "components/common/random/random.h"
#include "simulation/ground_truth/ground_truth.h"
#include "simulation/questions/question.h"
#include "simulation/questions/question_templates.h"

namespace mqa::questions {

struct GeneratorOptions {
  double max_share_yesno = 0.55;
  double max_share_open = 0.40;
  int min_family_count = 6;
  double hidden_exist_share = 0.5;
  double seen_threshold = 0.5;  // questions::kDefaultSeenThreshold (answerability.h)
};

// True when `a` is present in the scene and no instance shows at least `seen_threshold`.
bool AllInstancesHidden(const sim::FrameTruth& truth, const std::string& a, double seen_threshold);

// Answer counts per family, the state of the balancer.
class BalanceState {
 public:
  void Add(const Question& q);
  int Count(const std::string& family, const std::string& answer) const;
  int Total(const std::string& family) const;
  const std::map<std::string, std::map<std::string, int>>& counts() const { return counts_; }

  // Families a question belongs to.
  static std::vector<std::string> Families(const Program& p);

 private:
  std::map<std::string, std::map<std::string, int>> counts_;
  std::map<std::string, int> totals_;
};

// All well-posed programs on the scene with their answers (text and template
// filled with phrasing 0). Sorted deterministically.
std::vector<Question> CandidateQuestions(const sim::FrameTruth& truth,
                                         const QuestionTemplates& templates);

// Up to `count` questions for the scene (fewer only if the scene has fewer
// candidates). `balance` is the state from previously generated scenes.
std::vector<Question> GenerateQuestions(const sim::FrameTruth& truth,
                                        const QuestionTemplates& templates,
                                        const BalanceState& balance, int count, Rng& rng,
                                        const GeneratorOptions& options = {});

}  // namespace mqa::questions
