#pragma once
// When an object counts as seen, when a relation counts as observed, and when a question can be
// answered from what the camera has shown so far. One definition, used by the oracle (to decide
// when to stop and what is still missing) and by evaluation (to score whether a planner stopped
// in time, and the needs-manipulation subset). Dataset format version 2 (FORMAT.md) records
// the per-frame observations defined here.
//
// SEEN. Object o is seen in frame t when its ground-truth visible fraction (visible pixels /
// pixels when rendered alone, simulation/ground_truth) is at least `threshold` (default 0.5).
// V_t = the objects seen in frame t; the seen set S_t = V_0 u ... u V_t (ids are stable over
// an episode; once seen, an object stays seen even if it is covered again).
//
// MOVED / STAYED. Between frames t-1 and t an object moved when its centre p_WO moved at least
// kMovedM (0.01 m, about 4 px: the oracle's own "the occluder moved"), and stayed when it moved
// less than kStayedM (0.03 m).
//
// OBSERVED RELATION "x under y" (T_t is the ground truth of frame t, Under(T, y) the objects
// directly under y in T). Observed in frame t when either
//   stacked:  x and y are both in V_t and x is in Under(T_t, y) (the camera sees both while
//             they are stacked: depth shows which is on top), or
//   revealed: t > 0, y in V_{t-1}, x in Under(T_{t-1}, y), y moved, x stayed and x in V_t
//             (a push moved y and x shows where y lay).
//
// UNDERSIDE OF y RESOLVED in frame t with content R (the camera has seen everything under y):
//   stacked:  y in V_t and every object of R = Under(T_t, y) is in V_t (R may be empty: y lies
//             on the floor, which its depth shows: "seen to hold nothing"), or
//   revealed: t > 0, y in V_{t-1}, y moved, and every object of R = Under(T_{t-1}, y) stayed
//             and is in V_t (the area under y was uncovered; R empty is already resolved at
//             t-1 by the stacked case).
// TOP OF x RESOLVED in frame t with content R: x in V_t and every object of R = Above(T_t, x)
// (directly on x) is in V_t.
//
// Frame-0 facts. Questions are about the scene when asked: T_0, the truth of frame 0; inst(c) =
// the ids of category c in T_0. Established by frame t:
//   Rel(x, y):     "x under y" holds in T_0 and was observed (either way) in a frame <= t.
//   Underside(y):  every x in Under(T_0, y) has Rel(x, y), and y's underside was resolved in
//                  some frame <= t with content R subset of Under(T_0, y) (nothing else is
//                  under y).
//   Top(x):        x's top was resolved in some frame <= t with content R = Above(T_0, x).
//
// ANSWERABLE at t. A positive answer needs one observed instance of what it asserts; a negative
// answer ("no", "nothing", and the "no more than n" inside a count) needs every instance that
// could make it positive accounted for: each instance of A seen in a state that shows it does
// not make the answer positive, or the place the question names (under B) examined. With no
// instance of A in the scene, "every instance of A" is vacuous (the same closed-world rule for
// EXIST and SPATIAL_YESNO: a category absent from the scene needs no search):
//   EXIST(A) yes:           some a in inst(A) is in S_t.
//   EXIST(A) no:            inst(A) is empty: at once.
//   COUNT(A) = n:           inst(A) subset of S_t (n = 0: at once).
//   SPATIAL_YESNO(A,B) yes: Rel(a, b) for some a in inst(A), b in inst(B) with a under b in T_0.
//   SPATIAL_YESNO(A,B) no:  Underside(b) for every b in inst(B), or Top(a) for every a in
//                           inst(A) (at once when A is absent).
//   SPATIAL_WHAT(A) (a category or "nothing"): Underside(r) for every r in inst(A).
// Objects unrelated to the question never need to be seen, and a question answerable in
// frame 0 needs no manipulation.

#include <set>
#include <utility>
#include <vector>

#include "simulation/ground_truth/ground_truth.h"
#include "simulation/questions/question.h"

namespace mqa::questions {

inline constexpr double kDefaultSeenThreshold = 0.5;
inline constexpr double kMovedM = 0.01;
inline constexpr double kStayedM = 0.03;

// Ids seen in one frame, sorted.
std::vector<int> SeenInFrame(const sim::FrameTruth& truth,
                             double threshold = kDefaultSeenThreshold);

enum class ObservedHow { kStacked, kRevealed };
const char* ObservedHowName(ObservedHow how);  // "stacked", "revealed"

struct ObservedRelation {
  int lower = 0;  // "lower under upper"
  int upper = 0;
  ObservedHow how = ObservedHow::kStacked;
  bool operator==(const ObservedRelation&) const = default;
};

// An underside (what is under `object`) or a top (what is on `object`) resolved in a frame.
struct ObservedContent {
  int object = 0;
  std::vector<int> ids;  // sorted; empty: nothing under (resp. on) it
  ObservedHow how = ObservedHow::kStacked;
  bool operator==(const ObservedContent&) const = default;
};

// What one frame showed (the definitions above), each list sorted.
struct FrameObservations {
  std::vector<int> seen;                    // V_t
  std::vector<ObservedRelation> relations;  // "x under y" observed in this frame
  std::vector<ObservedContent> undersides;  // undersides resolved in this frame
  std::vector<ObservedContent> tops;        // tops resolved in this frame
};

// FrameObservations of frame t from the truths of frames t-1 (nullptr for t = 0) and t.
FrameObservations ObserveFrame(const sim::FrameTruth* previous, const sim::FrameTruth& now,
                               double threshold = kDefaultSeenThreshold);

// The observations of an episode so far, frame by frame (frame 0 first).
class SeenHistory {
 public:
  explicit SeenHistory(double threshold = kDefaultSeenThreshold) : threshold_(threshold) {}
  // Adds the next frame's truth.
  void Add(const sim::FrameTruth& truth);
  bool Seen(int id) const { return seen_.count(id) != 0; }
  // Seen in the latest frame.
  bool SeenNow(int id) const;
  const std::set<int>& ids() const { return seen_; }
  double threshold() const { return threshold_; }
  const std::vector<FrameObservations>& frames() const { return frames_; }

  // "lower under upper" observed in some frame (either way).
  bool RelationObserved(int lower, int upper) const;
  // Some frame resolved the underside of `upper` with content inside `allowed`.
  bool UndersideResolvedWithin(int upper, const std::set<int>& allowed) const;
  // Some frame resolved the top of `object` with content exactly `content` (sorted).
  bool TopResolvedAs(int object, const std::vector<int>& content) const;

 private:
  double threshold_;
  std::set<int> seen_;
  std::set<std::pair<int, int>> relations_;  // (lower, upper)
  std::vector<FrameObservations> frames_;
  sim::FrameTruth last_;
};

// The frame-0 facts above. `initial` is T_0.
bool RelationEstablished(const sim::FrameTruth& initial, const SeenHistory& seen, int lower,
                         int upper);
bool UndersideEstablished(const sim::FrameTruth& initial, const SeenHistory& seen, int upper);
bool TopEstablished(const sim::FrameTruth& initial, const SeenHistory& seen, int object);

// The objects the answer is about (sorted): instances of A (and B), and the objects stacked with
// the reference in T_0. `any_of` true when one observed instance suffices (EXIST yes).
struct Evidence {
  std::vector<int> ids;  // sorted
  bool any_of = false;
};
Evidence RequiredEvidence(const Program& program, const sim::FrameTruth& initial);

// The rule above. `initial` is T_0.
bool IsAnswerable(const Program& program, const sim::FrameTruth& initial, const SeenHistory& seen);

// The dataset version-1 rule, kept for comparison (frames[].answerable_v1): every object of
// RequiredEvidence seen in some frame (one of them for EXIST yes), whether or not the relation
// was ever shown.
bool IsAnswerableSeenOnly(const Program& program, const sim::FrameTruth& initial,
                          const SeenHistory& seen);

// What still has to be shown, as objects to uncover (sorted; empty iff answerable): the
// instances not yet seen (EXIST, COUNT); for a relation or an underside, the reference and
// the objects under it that are not seen in the latest frame (the oracle pushes their
// occluders); for a negative SPATIAL_YESNO, the shorter of the underside's list and the
// instances of A whose top is not established.
std::vector<int> MissingEvidence(const Program& program, const sim::FrameTruth& initial,
                                 const SeenHistory& seen);

}  // namespace mqa::questions
