#pragma once
// Why a closed-loop answer was wrong, from the simulator's truth (evaluation only: nothing
// downstream of the camera reads it). `mqa eval qa` gives every wrong answer one cause, the
// first stage of the pipeline that lost the evidence the question needed:
//
//   not_uncovered  an object the question needed never showed enough of itself: its true
//                  visible fraction stayed below the seen threshold at every step (the planner
//                  did not uncover it, or stopped before it did);
//   not_detected   it showed itself (visible fraction >= the threshold at some step) but no
//                  detection's mask matched its visible pixels (mask IoU >= 0.5) at any step;
//   misnamed       a detection matched it, but no node that such a detection continued ended
//                  with its category;
//   spurious       the answer rests on a node that never matched an object of its category
//                  (the detector saw something that is not there, or named a neighbour so);
//   duplicate      two nodes the answer counts matched one and the same object at different
//                  steps (an object the graph did not re-identify; the halves of an object split
//                  within one frame match nothing at IoU >= 0.5, so they are spurious);
//   relation       every object the question needed was detected and named, and the answer
//                  is still wrong: the relation (SPATIAL) was wrong or missing;
//   other          none of the above (e.g. two objects merged into one node);
//   error          the question was not parsed or answered.
//
// The needed objects, from the frame-0 truth the dataset's answer comes from:
//   EXIST(A), COUNT(A)    every instance of A (for EXIST "yes", one of them suffices: the
//                         cause is that of the instance that got furthest);
//   SPATIAL_YESNO(A, B)   the instances of B, and the instances of A directly under one;
//   SPATIAL_WHAT(A)       the instances of A, and the objects directly under one.
// An answer too high (EXIST "yes" for "no", a COUNT above the truth) is spurious or duplicate
// when its evidence shows it, else other; a SPATIAL "yes", or a category where the truth has
// nothing, is spurious when a node of its evidence is, else relation. A SPATIAL_WHAT answer
// naming another category than the truth's is spurious when a node of the answered category in
// its evidence is. An answer too low is charged to the needed object that got least far
// (not_uncovered < not_detected < misnamed), else relation (SPATIAL) or other.
//
// Known limits (README, "Why the wrong answers are wrong"): a node that matched the right object
// under its category and was later dropped by the graph (a refuted detection) leaves that object
// `misnamed`; for SPATIAL every needed object counts, though one reference with its lower object
// would have answered "yes"; a node that matched an object of another category is `spurious`,
// not `misnamed`; the answer is judged by the dataset's program, so a misparsed question shows as
// the stage its wrong program failed at, not as `error`.

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "components/common/questions/program.h"
#include "components/common/scene_graph/scene_graph.h"
#include "simulation/ground_truth/ground_truth.h"

namespace mqa::eval {

enum class AnswerError {
  kNone,
  kNotUncovered,
  kNotDetected,
  kMisnamed,
  kSpurious,
  kDuplicate,
  kRelation,
  kOther,
  kError
};
// "" for kNone, else the names above.
std::string_view AnswerErrorName(AnswerError e);
// Every cause but kNone, in the order of the list above (for tables).
const std::vector<AnswerError>& AnswerErrorCauses();

// One step of an episode as the evaluation saw it.
struct StepEvidence {
  std::map<int, double> visible;  // truth id -> its true visible fraction at this step
  // Per detection of the step: the node it continued (persistent id) and the truth object its
  // mask matched (mask IoU >= 0.5; 0: none).
  struct Match {
    int node = 0;
    int truth_id = 0;
  };
  std::vector<Match> matches;
};

struct AnsweredEpisode {
  questions::Program program;
  std::string truth_answer;
  std::string answer;  // "" with `error`
  std::string error;
  std::vector<int> evidence;  // persistent node ids the answer rests on (qa::AnswerResult)
};

// kNone when the answer is right. `initial`: the frame-0 truth (objects and relations);
// `graph`: the final graph the answer was read from.
AnswerError ClassifyAnswerError(const AnsweredEpisode& episode, const sim::FrameTruth& initial,
                                const std::vector<StepEvidence>& steps,
                                const graph::SceneGraph& graph, double seen_threshold = 0.5);

}  // namespace mqa::eval
