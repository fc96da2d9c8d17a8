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
};

struct OracleOptions {
  int max_steps = 5;
  double seen_threshold = questions::kDefaultSeenThreshold;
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
};

struct OracleEpisode {
  std::vector<Observation> observations;  // frame 0 and one after each push
  std::vector<OracleStep> steps;          // pushes taken
  std::vector<PushAction> actions;        // pushes, then a stop
  bool answerable = false;                // at the end
  std::string stop_reason;                // "answerable", "max_steps", "no_push_helps"
};

// The next push, or nullopt when nothing helps. `failed` holds (occluder,
// direction) pairs that did not work before.
std::optional<PlannedPush> PlanPush(const questions::Program& program,
                                    const sim::FrameTruth& initial,
                                    const questions::SeenHistory& seen, const Observation& now,
                                    const std::set<std::pair<int, int>>& failed);

// Runs the oracle to the end. `on_observation` (optional) is called after
// each Observe with the step index (0 = before any push).
OracleEpisode RunOracle(const questions::Program& program, OracleEnv& env,
                        const OracleOptions& options = {},
                        const std::function<void(int)>& on_observation = {});

}  // namespace mqa::oracle
