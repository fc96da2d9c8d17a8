#pragma once
// Balanced question generation for one scene.
//
// Candidates: every well-posed program on the scene (IsWellPosed): EXIST and
// COUNT about every category with a noun (absent ones included), SPATIAL_YESNO
// about (A, B) with B present once, SPATIAL_WHAT about A present once.
//
// Balance (as the entropy filtering of EmbodiedQA / CLEVR): answers are counted per family
// (BalanceState::Keys): EXIST and EXIST:<A>; COUNT and COUNT:<A>; SPATIAL_YESNO, SPATIAL_YESNO:<A>
// and SPATIAL_YESNO|ref:<seen|hidden> (the answer given the reference's frame-0 visibility);
// SPATIAL_WHAT and SPATIAL_WHAT|ref:<seen|hidden> counting "nothing" against "something". A
// candidate is rejected when, once added, its answer would hold more than `max_share_yesno`
// (yes/no families) or `max_share_open` (COUNT and SPATIAL_WHAT) of its family, once the family
// has `min_family_count` questions, and it is the family's strictly leading answer (so ties
// never block a family). COUNT:<A> and the |ref:seen families are counted but not capped (capping
// them starved the spatial types on real scenes); the |ref:hidden ones are capped
// (`cap_hidden_reference`, version 5: with the reach bound, questions about a buried reference
// would otherwise mostly answer "no" or "nothing"); every family weighs in the draw: survivors
// are drawn with weight prod over families 1 / (1 + n(family, answer))^2, so rare answers, and
// answers rare given the reference's visibility, are preferred. When all candidates of a type
// are rejected the type is skipped for this question (falling back to the least unbalanced
// candidate if every type is). The state passed in is that of every earlier scene of the split
// (dataset_generator.h), so a split of any size is balanced from its first scenes on.
//
// Hard negatives: a SPATIAL_YESNO "no" is one of four kinds (SpatialNegativeKind): A absent,
// A apart from B (present, under nothing of B's and not on it), A on top of B, A under another
// object. When a "no" is drawn, with probability `hard_negative_share` (0.75) it is replaced by a
// drawn "no" whose A is present (kind drawn uniformly among the kinds the scene offers, then the
// question by weight), so at least about 3 in 4 negatives are not answered by "A is absent".
//
// Reach: a question is asked only when what it needs the camera to show lies under at most
// `max_layers_above` layers at frame 0 (EvidenceLayersAbove; negative: no bound). The 5-push
// budget cannot dig out an object at the bottom of a tall tower (dataset FORMAT.md, version 5:
// the oracle's answerable share by burial depth), and a question no push sequence of the
// budget can answer measures the scene generator, not the planner (as EmbodiedQA asks only
// about targets the shortest-path oracle reaches).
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
  double hard_negative_share = 0.75;
  double seen_threshold = 0.5;  // questions::kDefaultSeenThreshold (answerability.h)
  int max_layers_above = 3;     // reach bound (above); negative: none
  // Cap the |ref:hidden families too (version 5): with the reach bound, "no" and "nothing" would
  // otherwise answer most questions about a buried reference.
  bool cap_hidden_reference = true;
};

// How deep what `program` needs the camera to show is buried at frame 0: over the evidence
// objects not seen in `truth` (MissingEvidence after frame 0, answerability.h), the largest
// LayersAbove (question.h), or the smallest for an EXIST yes (one instance suffices); 0 when the
// question is answerable at frame 0.
int EvidenceLayersAbove(const Program& program, const sim::FrameTruth& truth,
                        double seen_threshold);

// True when `a` is present in the scene and no instance shows at least `seen_threshold`.
bool AllInstancesHidden(const sim::FrameTruth& truth, const std::string& a, double seen_threshold);

// "absent", "apart", "on_top", "under_other" for a SPATIAL_YESNO whose answer is "no" on
// `truth`; "" for anything else.
std::string SpatialNegativeKind(const Program& p, const sim::FrameTruth& truth);

// Answer counts per family, the state of the balancer.
class BalanceState {
 public:
  void Add(const Question& q);
  int Count(const std::string& family, const std::string& answer) const;
  int Total(const std::string& family) const;
  const std::map<std::string, std::map<std::string, int>>& counts() const { return counts_; }

  // (family, answer key) pairs a question counts in.
  static std::vector<std::pair<std::string, std::string>> Keys(const Question& q);
  // Whether a family is capped at max_share_yesno (two answers) rather than max_share_open.
  static bool IsBinaryFamily(const std::string& family);

 private:
  std::map<std::string, std::map<std::string, int>> counts_;
  std::map<std::string, int> totals_;
};

// All well-posed programs on the scene with their answers (text and template
// filled with phrasing 0), reference_at_frame0 and evidence_layers_above. Sorted
// deterministically.
std::vector<Question> CandidateQuestions(const sim::FrameTruth& truth,
                                         const QuestionTemplates& templates,
                                         double seen_threshold = 0.5);

// Up to `count` questions for the scene (fewer only if the scene has fewer
// candidates). `balance` is the state from previously generated scenes.
std::vector<Question> GenerateQuestions(const sim::FrameTruth& truth,
                                        const QuestionTemplates& templates,
                                        const BalanceState& balance, int count, Rng& rng,
                                        const GeneratorOptions& options = {});

}  // namespace mqa::questions
