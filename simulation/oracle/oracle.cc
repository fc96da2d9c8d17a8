#include "simulation/oracle/oracle.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace mqa::oracle {
namespace {

constexpr double kApproachGapPx = 6.0;  // tool starts this far from the occluder's edge
// The push tool is a rod of radius 0.01 m (robot::PushPlannerOptions::tool_radius_m), whose
// axis starts over the cell centre and travels kPushPx (robot::PushPlanner): it meets the
// occluder when its axis is this far from the occluder's edge (px at the bin floor).
constexpr double kToolRadiusPx = 0.01 * kFocalPx / kCameraHeightM;
constexpr double kMovedPx = 4.0;

const sim::ObjectTruth* FindTruth(const sim::FrameTruth& t, int id) {
  for (const auto& o : t.objects) {
    if (o.id == id) return &o;
  }
  return nullptr;
}

const Footprint* FindFootprint(const Observation& obs, int id) {
  for (const auto& f : obs.footprints) {
    if (f.id == id) return &f;
  }
  return nullptr;
}

int CellOf(double px) {
  return std::clamp(static_cast<int>(std::lround((px - 4.0) / kCellPx)), 0, kGridCells - 1);
}

// Best push of `occluder` off `target`.
std::optional<PlannedPush> BestPush(const Observation& now, int target, int occluder,
                                    const std::set<std::pair<int, int>>& failed) {
  const Footprint* occ = FindFootprint(now, occluder);
  const Footprint* tgt = FindFootprint(now, target);
  if (occ == nullptr || occ->polygon.size() < 3) return std::nullopt;
  std::optional<PlannedPush> best;
  for (int d = 0; d < 8; ++d) {
    if (failed.count({occluder, d}) != 0) continue;
    const Eigen::Vector2d u = DirectionPx(d);
    const Eigen::Vector2d start = occ->Centroid() - (occ->Support(u) + kApproachGapPx) * u;
    PlannedPush p;
    p.action = {CellOf(start.x()), CellOf(start.y()), d, false};
    const Eigen::Vector2d cell(kCellPx * p.action.grid_x + 4.0, kCellPx * p.action.grid_y + 4.0);
    // The planner (and ToyWorld) refuse a start whose point lies outside the bin floor.
    if (cell.minCoeff() < BinLoPx() || cell.maxCoeff() > BinHiPx()) continue;
    // Distance the occluder travels once the tool's rim reaches it.
    const double gap = (occ->Centroid() - cell).dot(u) - occ->Support(u) - kToolRadiusPx;
    const double travel = std::max(0.0, kPushPx - std::max(0.0, gap));
    const Footprint moved = occ->Translated(travel * u);
    double score = 0.0;
    if (tgt != nullptr) score += 10.0 * OverlapAreaPx(moved, *tgt);
    for (const Footprint& other : now.footprints) {
      if (other.id == occluder || other.id == target) continue;
      score += OverlapAreaPx(moved, other);
      if (other.Contains(cell)) score += 200.0;
    }
    if (tgt != nullptr && tgt->Contains(cell)) score += 200.0;
    score += 5.0 * OutsideBinAreaPx(moved);
    p.target = target;
    p.occluder = occluder;
    p.score = score;
    if (!best || score < best->score) best = p;
  }
  return best;
}

}  // namespace

std::optional<PlannedPush> PlanPush(const questions::Program& program,
                                    const sim::FrameTruth& initial,
                                    const questions::SeenHistory& seen, const Observation& now,
                                    const std::set<std::pair<int, int>>& failed) {
  std::vector<int> missing = questions::MissingEvidence(program, initial, seen);
  // Least occluded target first (fewest occluders now, then id).
  std::vector<std::pair<size_t, int>> order;
  for (const int id : missing) {
    const sim::ObjectTruth* o = FindTruth(now.truth, id);
    order.push_back({o != nullptr ? o->occluders.size() : 0, id});
  }
  std::sort(order.begin(), order.end());
  for (const auto& [n, target] : order) {
    const sim::ObjectTruth* t = FindTruth(now.truth, target);
    if (t == nullptr) continue;
    // Topmost occluders first: those with the fewest occluders of their own.
    std::vector<std::pair<size_t, int>> occluders;
    for (const int occ : t->occluders) {
      const sim::ObjectTruth* o = FindTruth(now.truth, occ);
      occluders.push_back({o != nullptr ? o->occluders.size() : 0, occ});
    }
    std::sort(occluders.begin(), occluders.end());
    std::optional<PlannedPush> best;
    for (const auto& [m, occ] : occluders) {
      const auto p = BestPush(now, target, occ, failed);
      if (p && (!best || p->score < best->score)) best = p;
      if (best && m == 0 && best->score < 1.0) break;  // a clean push of a top object
    }
    if (best) return best;
  }
  return std::nullopt;
}

OracleEpisode RunOracle(const questions::Program& program, OracleEnv& env,
                        const OracleOptions& options,
                        const std::function<void(int)>& on_observation) {
  OracleEpisode ep;
  questions::SeenHistory seen(options.seen_threshold);
  ep.observations.push_back(env.Observe());
  if (on_observation) on_observation(0);
  const sim::FrameTruth initial = ep.observations.front().truth;  // a copy: observations grow
  seen.Add(initial);
  std::set<std::pair<int, int>> failed;
  ep.stop_reason = "max_steps";
  while (true) {
    if (questions::IsAnswerable(program, initial, seen)) {
      ep.stop_reason = "answerable";
      break;
    }
    if (static_cast<int>(ep.steps.size()) >= options.max_steps) break;
    const auto plan = PlanPush(program, initial, seen, ep.observations.back(), failed);
    if (!plan) {
      ep.stop_reason = "no_push_helps";
      break;
    }
    OracleStep step;
    step.plan = *plan;
    step.result = env.Push(plan->action);
    const Observation before = ep.observations.back();
    Observation after = env.Observe();
    if (on_observation) on_observation(static_cast<int>(ep.steps.size()) + 1);
    const Footprint* f0 = FindFootprint(before, plan->occluder);
    const Footprint* f1 = FindFootprint(after, plan->occluder);
    step.occluder_moved = step.result.accepted && f0 != nullptr && f1 != nullptr &&
                          (f1->Centroid() - f0->Centroid()).norm() >= kMovedPx;
    if (!step.occluder_moved) failed.insert({plan->occluder, plan->action.direction});
    seen.Add(after.truth);
    ep.observations.push_back(std::move(after));
    ep.actions.push_back(plan->action);
    ep.steps.push_back(step);
  }
  ep.answerable = questions::IsAnswerable(program, initial, seen);
  PushAction stop;
  stop.stop = true;
  ep.actions.push_back(stop);
  return ep;
}

}  // namespace mqa::oracle
