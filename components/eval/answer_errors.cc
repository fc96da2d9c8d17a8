#include "components/eval/answer_errors.h"

#include <algorithm>
#include <cstdlib>
#include <set>

#include "simulation/questions/question.h"

namespace mqa::eval {
namespace {

using questions::QuestionType;

// How far the pipeline carried one needed object (ordered: a later stage got further).
enum Stage { kHidden = 0, kUndetected = 1, kWronglyNamed = 2, kNamed = 3 };

AnswerError ErrorOf(Stage s) {
  switch (s) {
    case kHidden:
      return AnswerError::kNotUncovered;
    case kUndetected:
      return AnswerError::kNotDetected;
    case kWronglyNamed:
      return AnswerError::kMisnamed;
    case kNamed:
      break;
  }
  return AnswerError::kOther;
}

Stage StageOf(int id, const sim::FrameTruth& initial, const std::vector<StepEvidence>& steps,
              const graph::SceneGraph& graph, double seen_threshold) {
  // Seen at some step, and matched at some step (matching takes only objects with visible
  // pixels, so a match is at a step where it showed itself).
  bool seen = false, matched = false;
  std::set<int> nodes;
  for (const StepEvidence& s : steps) {
    const auto v = s.visible.find(id);
    if (v != s.visible.end() && v->second >= seen_threshold) seen = true;
    for (const StepEvidence::Match& m : s.matches) {
      if (m.truth_id != id) continue;
      matched = true;
      nodes.insert(m.node);
    }
  }
  if (!seen && !matched) return kHidden;
  if (!matched) return kUndetected;
  const sim::ObjectTruth* o = initial.FindObject(id);
  for (const int n : nodes) {
    const graph::Node* node = graph.FindNode(n);
    if (node != nullptr && o != nullptr && node->category == o->category) return kNamed;
  }
  return kWronglyNamed;
}

// The truth objects the nodes matched, over every step (node -> truth ids).
std::map<int, std::set<int>> TruthOfNodes(const std::vector<StepEvidence>& steps) {
  std::map<int, std::set<int>> out;
  for (const StepEvidence& s : steps) {
    for (const StepEvidence::Match& m : s.matches) {
      if (m.truth_id != 0) out[m.node].insert(m.truth_id);
    }
  }
  return out;
}

// Whether the answer's evidence shows a spurious or a duplicated node of `category`.
AnswerError OverAnswer(const std::vector<int>& evidence, const std::string& category,
                       const sim::FrameTruth& initial, const std::vector<StepEvidence>& steps,
                       const graph::SceneGraph& graph) {
  const std::map<int, std::set<int>> truth_of = TruthOfNodes(steps);
  std::map<int, int> nodes_per_object;
  for (const int n : evidence) {
    const graph::Node* node = graph.FindNode(n);
    if (node == nullptr || (!category.empty() && node->category != category)) continue;
    bool real = false;
    const auto it = truth_of.find(n);
    if (it != truth_of.end()) {
      for (const int id : it->second) {
        const sim::ObjectTruth* o = initial.FindObject(id);
        if (o != nullptr && o->category == node->category) {
          real = true;
          ++nodes_per_object[id];
        }
      }
    }
    if (!real) return AnswerError::kSpurious;
  }
  for (const auto& [id, count] : nodes_per_object) {
    if (count > 1) return AnswerError::kDuplicate;
  }
  return AnswerError::kOther;
}

}  // namespace

std::string_view AnswerErrorName(AnswerError e) {
  switch (e) {
    case AnswerError::kNone:
      return "";
    case AnswerError::kNotUncovered:
      return "not_uncovered";
    case AnswerError::kNotDetected:
      return "not_detected";
    case AnswerError::kMisnamed:
      return "misnamed";
    case AnswerError::kSpurious:
      return "spurious";
    case AnswerError::kDuplicate:
      return "duplicate";
    case AnswerError::kRelation:
      return "relation";
    case AnswerError::kOther:
      return "other";
    case AnswerError::kError:
      return "error";
  }
  return "other";
}

const std::vector<AnswerError>& AnswerErrorCauses() {
  static const std::vector<AnswerError> causes = {
      AnswerError::kNotUncovered, AnswerError::kNotDetected, AnswerError::kMisnamed,
      AnswerError::kSpurious,     AnswerError::kDuplicate,   AnswerError::kRelation,
      AnswerError::kOther,        AnswerError::kError};
  return causes;
}

AnswerError ClassifyAnswerError(const AnsweredEpisode& e, const sim::FrameTruth& initial,
                                const std::vector<StepEvidence>& steps,
                                const graph::SceneGraph& graph, double seen_threshold) {
  if (!e.error.empty() || e.answer.empty()) return AnswerError::kError;
  if (e.answer == e.truth_answer) return AnswerError::kNone;
  const questions::Program& p = e.program;
  const auto stage = [&](int id) { return StageOf(id, initial, steps, graph, seen_threshold); };
  // The least far of `ids` (an answer too low is charged to it); kNamed when all were named.
  const auto least = [&](const std::vector<int>& ids) {
    Stage s = kNamed;
    for (const int id : ids) s = std::min(s, stage(id));
    return s;
  };
  switch (p.type) {
    case QuestionType::kExist:
    case QuestionType::kCount: {
      const std::vector<int> instances = questions::InstancesOf(initial, p.a);
      const bool too_high = p.type == QuestionType::kExist
                                ? e.answer == questions::kAnswerYes
                                : std::atoi(e.answer.c_str()) > std::atoi(e.truth_answer.c_str());
      if (too_high) return OverAnswer(e.evidence, p.a, initial, steps, graph);
      if (p.type == QuestionType::kExist) {
        // One instance would have answered: the cause is that of the one that got furthest.
        Stage best = kHidden;
        for (const int id : instances) best = std::max(best, stage(id));
        return ErrorOf(best);
      }
      return ErrorOf(least(instances));
    }
    case QuestionType::kSpatialYesNo:
    case QuestionType::kSpatialWhat: {
      const std::string& ref = p.type == QuestionType::kSpatialYesNo ? p.b : p.a;
      const std::vector<int> refs = questions::InstancesOf(initial, ref);
      std::vector<int> needed = refs;
      for (const int r : refs) {
        for (const int under : questions::ObjectsUnder(initial, r)) {
          const sim::ObjectTruth* o = initial.FindObject(under);
          if (p.type == QuestionType::kSpatialWhat || (o != nullptr && o->category == p.a)) {
            needed.push_back(under);
          }
        }
      }
      // Too high: "yes" for "no", or a category where the truth has nothing under the
      // reference. The evidence holds the reference nodes and the nodes under them.
      const bool too_high = p.type == QuestionType::kSpatialYesNo
                                ? e.answer == questions::kAnswerYes
                                : e.truth_answer == questions::kAnswerNothing;
      if (too_high) {
        const AnswerError over = OverAnswer(e.evidence, "", initial, steps, graph);
        return over == AnswerError::kSpurious ? over : AnswerError::kRelation;
      }
      // Another category than the truth's: from a node of it that is not there, or else as an
      // answer too low.
      if (p.type == QuestionType::kSpatialWhat && e.answer != questions::kAnswerNothing &&
          OverAnswer(e.evidence, e.answer, initial, steps, graph) == AnswerError::kSpurious) {
        return AnswerError::kSpurious;
      }
      const Stage s = least(needed);
      return s == kNamed ? AnswerError::kRelation : ErrorOf(s);
    }
  }
  return AnswerError::kOther;
}

}  // namespace mqa::eval
