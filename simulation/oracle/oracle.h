#pragma once
// The least-action-steps oracle (Deng et al., "Scene Graph for Active
// Exploration in Cluttered Scenario"): the demonstrations the planner imitates.
//
//   EXIST:   no action if the object is absent or already seen; otherwise push
//            away one occluder of (the least occluded) instance.
//   COUNT:   push away every occluder of every unseen instance.
//   SPATIAL: no action if the two objects are not stacked; otherwise push the
//            one on top away.
// All three are one rule: while the question is not answerable
// (questions/answerability.h), take the unseen evidence object with the
// fewest occluders and push its topmost occluder off it. The push (cell,
// direction) is chosen so that the occluder's footprint, moved 56 px minus the
// approach gap (cell centre to footprint edge, less the tool rod's 0.01 m radius; the
// robot's planner starts the rod's axis over the cell centre and moves it 56 px = 0.15 m
// at the bin floor), leaves the target and lands in free space inside the bin:
// start cells whose centre lies outside the bin floor are never proposed (the planner
// refuses them: out of bin); score = 10 * overlap(target) + overlap(other objects) + 5 * area
// outside the bin + 200 if the tool would come down on an object; lowest score wins (ties: lower
// direction). After each push the outcome is checked; a push that was refused or did not move the
// occluder (moved less than 4 px) is never tried again and the oracle re-plans. It stops when
// answerable, when no push can help, or after max_steps pushes; the action list always ends with a
// stop.
//
// Reachability: an env that can tell (OracleEnv::PredictRefusal: the same push planner, depth
// and IK check the driver runs, without moving anything) drops the candidates it would refuse
// before any is tried (past a missing object whose pushes are all refused, as when its occluder
// lies against the wall, to the next object's; at most 128 checks a step), so a refused push
// costs no step; a push refused anyway is marked failed and the oracle re-plans without counting
// a step (at most max_refusals per episode).
//
// Lookahead (when the env can checkpoint, as the simulation can): the geometric score only
// ranks candidates (CandidatePushes: up to trials_per_step = 32 distinct reachable starts beside
// the occluders, at most two per (occluder, direction) first, so several sides of the stack are
// tried). Each is tried in the env from a checkpoint of the step's state and valued by the
// evidence still missing under the answerability rule (questions/answerability.h): +10 when it
// makes the question answerable, +2 for each object that leaves MissingEvidence, + the gain in
// visible fraction of each missing object, + layer_value (0.3) for each layer of objects taken off
// a missing object (minus as much for each piled on), + 0.1 if the occluder moved >= 4 px; refused
// trials are discarded. The best (first among equals) is taken: at once when it makes the question
// answerable (no further trials), else by rolling back and executing it for real. Same inputs,
// same trials, same bytes (the env is deterministic).

#include <functional>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "simulation/ground_truth/ground_truth.h"
#include "simulation/oracle/footprint.h"
#include "simulation/questions/answerability.h"
#include "simulation/questions/question.h"

namespace mqa::oracle {

// The same fields as idl mqa::msg::PushAction (what the planner emits).
struct PushAction {
  int grid_x = 0;     // 0..27
  int grid_y = 0;     // 0..27
  int direction = 0;  // 0..7, 45 degree steps, 0 = +u of the image
  bool stop = false;
  bool operator==(const PushAction&) const = default;
};

struct PushResult {
  bool accepted = false;
  std::string reason;      // why it was refused
  std::vector<int> moved;  // ids that moved
};

// What the oracle looks at each step.
struct Observation {
  sim::FrameTruth truth;
  std::vector<Footprint> footprints;  // one per object, any order
};

// The world the oracle acts in (the simulation, or a test double).
class OracleEnv {
 public:
  virtual ~OracleEnv() = default;
  virtual Observation Observe() = 0;
  virtual PushResult Push(const PushAction& action) = 0;
  // Optional lookahead for the oracle (it owns the simulator; a planner never does):
  // Checkpoint() keeps the current state in a slot of its own (separate from any other saved
  // state, e.g. EpisodeWorld::SaveState), Rollback() returns to it (any number of times).
  virtual bool CanCheckpoint() const { return false; }
  // Why the env would refuse `action` in its current state ("" when it would accept it or
  // cannot tell). Moves nothing.
  virtual std::string PredictRefusal(const PushAction& /*action*/) { return ""; }
  virtual void Checkpoint() {}
  virtual void Rollback() {}
};

struct OracleOptions {
  int max_steps = 5;
  double seen_threshold = questions::kDefaultSeenThreshold;
  // Pushes tried in the simulator per step when the env can checkpoint (0: plan geometrically
  // only, as without a checkpoint).
  // 32 since 2026-12-23 (8 before): on the format-5 hard test split of seed 31 (500 episodes)
  // 8 / 16 / 32 trials end answerable in 0.940 / 0.948 / 0.952, with fewer pushes (345 / 272 /
  // 234), at about half the episodes per minute.
  int trials_per_step = 32;
  // Value of one layer taken off a missing object in a trial (questions::LayersAbove), so that
  // digging into a pile counts before the object shows (a layer piled on costs the same).
  double layer_value = 0.3;
  // Pushes refused by the env (not predicted) tolerated per episode before it stops.
  int max_refusals = 8;
};

struct PlannedPush {
  PushAction action;
  int target = 0;    // the evidence object to reveal
  int occluder = 0;  // the object pushed away
  double score = 0.0;
};

struct OracleStep {
  PlannedPush plan;
  PushResult result;
  bool occluder_moved = false;
  int trials = 0;       // pushes tried in the simulator before this one was chosen
  int unreachable = 0;  // candidates dropped because the env predicted a refusal
};

struct OracleEpisode {
  std::vector<Observation> observations;  // frame 0 and one after each push
  std::vector<OracleStep> steps;          // pushes taken
  std::vector<PushAction> actions;        // pushes, then a stop
  bool answerable = false;                // at the end
  std::string stop_reason;                // "answerable", "max_steps", "no_push_helps"
  int refused = 0;                        // pushes the env refused (no step taken)
};

// The next push, or nullopt when nothing helps. `failed` holds (occluder,
// direction) pairs that did not work before.
std::optional<PlannedPush> PlanPush(const questions::Program& program,
                                    const sim::FrameTruth& initial,
                                    const questions::SeenHistory& seen, const Observation& now,
                                    const std::set<std::pair<int, int>>& failed);

// Up to `max_count` distinct pushes, best geometric score first: for the missing evidence
// objects (least occluded first) and each of their occluders, every direction and start
// offsets beside the occluder (never on it, on the target or outside the bin floor).
std::vector<PlannedPush> CandidatePushes(const questions::Program& program,
                                         const sim::FrameTruth& initial,
                                         const questions::SeenHistory& seen, const Observation& now,
                                         const std::set<std::pair<int, int>>& failed,
                                         int max_count);

// Runs the oracle to the end. `on_observation` (optional) is called after
// each Observe with the step index (0 = before any push).
OracleEpisode RunOracle(const questions::Program& program, OracleEnv& env,
                        const OracleOptions& options = {},
                        const std::function<void(int)>& on_observation = {});

}  // namespace mqa::oracle
