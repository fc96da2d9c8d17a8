#pragma once
// When an object counts as seen, and when a question can be answered from what
// has been seen so far. One definition, used by the oracle (to decide when to
// stop) and by evaluation (to score whether a planner stopped in time).
//
// SEEN. Object o is seen in frame t when its ground-truth visible fraction
// (visible pixels / pixels when rendered alone, simulation/ground_truth) is at
// least `threshold` (default 0.5): at least half of it shows. The seen set
// S_t = union of the objects seen in frames 0..t (ids are stable over an
// episode; once seen, an object stays seen even if it is covered again).
//
// ANSWERABLE. Let T_0 be the ground truth of the first frame (the question is
// about the scene as it was when asked) and inst(c) the ids of category c in
// T_0. The evidence a question needs, E, is:
//   EXIST(A), answer yes:  any one instance of A  (answerable iff inst(A) meets S_t)
//   EXIST(A), answer no:   nothing (A absent: every instance, of which there are
//                          none, is seen; answerable at once, as in the paper)
//   COUNT(A):              all of inst(A)
//   SPATIAL_YESNO(A, B):   every instance of B, and every instance of A stacked
//                          with B (above or below it) in T_0
//   SPATIAL_WHAT(A):       every instance of A, and every object under A in T_0
// and the question is answerable at t iff E is a subset of S_t (for EXIST yes:
// iff some instance of A is in S_t). Hence objects that are unrelated to the
// question never need to be seen, and a question whose evidence is visible in
// the first frame needs no action.

#include <set>
#include <vector>

#include "simulation/ground_truth/ground_truth.h"
#include "simulation/questions/question.h"

namespace mqa::questions {

inline constexpr double kDefaultSeenThreshold = 0.5;

// Ids seen in one frame, sorted.
std::vector<int> SeenInFrame(const sim::FrameTruth& truth,
                             double threshold = kDefaultSeenThreshold);

// The seen set S_t, accumulated over the frames of an episode.
class SeenHistory {
 public:
  explicit SeenHistory(double threshold = kDefaultSeenThreshold) : threshold_(threshold) {}
  void Add(const sim::FrameTruth& truth);
  bool Seen(int id) const { return seen_.count(id) != 0; }
  const std::set<int>& ids() const { return seen_; }
  double threshold() const { return threshold_; }

 private:
  double threshold_;
  std::set<int> seen_;
};

// What must be seen. `any_of` true means one id of `ids` suffices (EXIST yes).
struct Evidence {
  std::vector<int> ids;  // sorted
  bool any_of = false;
};
Evidence RequiredEvidence(const Program& program, const sim::FrameTruth& initial);

// The rule above. `initial` is T_0.
bool IsAnswerable(const Program& program, const sim::FrameTruth& initial, const SeenHistory& seen);

// Evidence ids not yet seen (empty when answerable). For any_of evidence, all
// candidates when none is seen yet.
std::vector<int> MissingEvidence(const Program& program, const sim::FrameTruth& initial,
                                 const SeenHistory& seen);

}  // namespace mqa::questions
