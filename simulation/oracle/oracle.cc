#include "simulation/oracle/oracle.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <tuple>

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

// Geometric pushes of `occluder` off `target`, appended to `out`: every direction, start
// offsets beside the occluder (gap along the stroke, offset across it).
void PushesOf(const Observation& now, int target, int occluder,
              const std::set<std::pair<int, int>>& failed, std::vector<PlannedPush>* out) {
  const Footprint* occ = FindFootprint(now, occluder);
  const Footprint* tgt = FindFootprint(now, target);
  if (occ == nullptr || occ->polygon.size() < 3) return;
  constexpr double kGapsPx[] = {kApproachGapPx, kApproachGapPx + kCellPx};
  constexpr double kAcrossPx[] = {0.0, -kCellPx, kCellPx};
  for (int d = 0; d < 8; ++d) {
    if (failed.count({occluder, d}) != 0) continue;
    const Eigen::Vector2d u = DirectionPx(d);
    const Eigen::Vector2d across(-u.y(), u.x());
    for (const double g : kGapsPx) {
      for (const double a : kAcrossPx) {
        const Eigen::Vector2d start = occ->Centroid() - (occ->Support(u) + g) * u + a * across;
        PlannedPush p;
        p.action = {CellOf(start.x()), CellOf(start.y()), d, false};
        const Eigen::Vector2d cell(kCellPx * p.action.grid_x + 4.0,
                                   kCellPx * p.action.grid_y + 4.0);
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
        // A start on the occluder puts the tool on top of it: the stroke skims over it.
        if (occ->Contains(cell)) score += 400.0;
        // The stroke must reach the occluder.
        if (travel <= kMovedPx) score += 400.0;
        score += 5.0 * OutsideBinAreaPx(moved);
        p.target = target;
        p.occluder = occluder;
        p.score = score;
        out->push_back(p);
      }
    }
  }
}

// Missing evidence, least occluded first (fewest occluders now, then id).
std::vector<int> TargetOrder(const questions::Program& program, const sim::FrameTruth& initial,
                             const questions::SeenHistory& seen, const Observation& now) {
  std::vector<std::pair<size_t, int>> order;
  for (const int id : questions::MissingEvidence(program, initial, seen)) {
    const sim::ObjectTruth* o = FindTruth(now.truth, id);
    if (o == nullptr) continue;
    order.push_back({o->occluders.size(), id});
  }
  std::sort(order.begin(), order.end());
  std::vector<int> ids;
  for (const auto& [n, id] : order) ids.push_back(id);
  return ids;
}

double VisibleFraction(const sim::FrameTruth& t, int id) {
  const sim::ObjectTruth* o = FindTruth(t, id);
  return o != nullptr ? o->visible_fraction : 0.0;
}

bool OccluderMoved(const PushResult& result, const Observation& before, const Observation& after,
                   int occluder) {
  const Footprint* f0 = FindFootprint(before, occluder);
  const Footprint* f1 = FindFootprint(after, occluder);
  return result.accepted && f0 != nullptr && f1 != nullptr &&
         (f1->Centroid() - f0->Centroid()).norm() >= kMovedPx;
}

}  // namespace

std::vector<PlannedPush> CandidatePushes(const questions::Program& program,
                                         const sim::FrameTruth& initial,
                                         const questions::SeenHistory& seen, const Observation& now,
                                         const std::set<std::pair<int, int>>& failed,
                                         int max_count) {
  std::vector<PlannedPush> out;
  std::set<std::tuple<int, int, int>> taken;  // (grid_x, grid_y, direction)
  for (const int target : TargetOrder(program, initial, seen, now)) {
    if (static_cast<int>(out.size()) >= max_count) break;
    const sim::ObjectTruth* t = FindTruth(now.truth, target);
    std::vector<PlannedPush> all;
    for (const int occ : t->occluders) PushesOf(now, target, occ, failed, &all);
    // Topmost occluders first among equal scores (fewest occluders of their own), then id.
    auto depth = [&](int id) {
      const sim::ObjectTruth* o = FindTruth(now.truth, id);
      return o != nullptr ? o->occluders.size() : 0;
    };
    std::stable_sort(all.begin(), all.end(), [&](const PlannedPush& a, const PlannedPush& b) {
      if (a.score != b.score) return a.score < b.score;
      const size_t da = depth(a.occluder), db = depth(b.occluder);
      if (da != db) return da < db;
      return a.occluder < b.occluder;
    });
    // Two passes for variety: first at most two starts per (occluder, direction), then the rest.
    std::map<std::pair<int, int>, int> per;
    for (int pass = 0; pass < 2; ++pass) {
      for (const PlannedPush& p : all) {
        if (static_cast<int>(out.size()) >= max_count) break;
        const std::tuple<int, int, int> key{p.action.grid_x, p.action.grid_y, p.action.direction};
        if (taken.count(key) != 0) continue;
        if (pass == 0 && per[{p.occluder, p.action.direction}] >= 2) continue;
        ++per[{p.occluder, p.action.direction}];
        taken.insert(key);
        out.push_back(p);
      }
    }
  }
  return out;
}

std::optional<PlannedPush> PlanPush(const questions::Program& program,
                                    const sim::FrameTruth& initial,
                                    const questions::SeenHistory& seen, const Observation& now,
                                    const std::set<std::pair<int, int>>& failed) {
  const std::vector<PlannedPush> c = CandidatePushes(program, initial, seen, now, failed, 1);
  if (c.empty()) return std::nullopt;
  return c.front();
}

namespace {

// Up to `limit` candidates the env does not predict to refuse, in CandidatePushes order over
// every missing object: when the first object's pushes are all refused (its occluder against the
// wall), the next object's are asked, up to kMaxPredictions refusal checks per step.
std::vector<PlannedPush> ReachableCandidates(const questions::Program& program,
                                             const sim::FrameTruth& initial,
                                             const questions::SeenHistory& seen,
                                             const Observation& now,
                                             const std::set<std::pair<int, int>>& failed, int limit,
                                             OracleEnv& env, int* unreachable) {
  constexpr int kMaxPredictions = 128;
  const std::vector<PlannedPush> pool =
      CandidatePushes(program, initial, seen, now, failed, std::numeric_limits<int>::max());
  std::vector<PlannedPush> out;
  int predictions = 0;
  for (const PlannedPush& p : pool) {
    if (static_cast<int>(out.size()) >= limit || predictions >= kMaxPredictions) break;
    ++predictions;
    if (!env.PredictRefusal(p.action).empty()) {
      ++*unreachable;
      continue;
    }
    out.push_back(p);
  }
  return out;
}

}  // namespace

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
  const bool lookahead = env.CanCheckpoint() && options.trials_per_step > 0;
  ep.stop_reason = "max_steps";
  while (true) {
    if (questions::IsAnswerable(program, initial, seen)) {
      ep.stop_reason = "answerable";
      break;
    }
    if (static_cast<int>(ep.steps.size()) >= options.max_steps) break;
    if (ep.refused > options.max_refusals) {
      ep.stop_reason = "no_push_helps";
      break;
    }
    const Observation& before = ep.observations.back();
    OracleStep step;
    const std::vector<PlannedPush> candidates =
        ReachableCandidates(program, initial, seen, before, failed,
                            lookahead ? options.trials_per_step : 1, env, &step.unreachable);
    if (candidates.empty()) {
      ep.stop_reason = "no_push_helps";
      break;
    }
    std::optional<Observation> after;
    if (!lookahead) {
      step.plan = candidates.front();
      step.result = env.Push(step.plan.action);
      if (!step.result.accepted) {  // costs no step: mark it and re-plan
        failed.insert({step.plan.occluder, step.plan.action.direction});
        ++ep.refused;
        continue;
      }
      after = env.Observe();
    } else {
      // Try each candidate from the same state; score by the evidence it leaves missing.
      const std::vector<int> missing = questions::MissingEvidence(program, initial, seen);
      std::vector<int> layers_before;  // per missing object, once for every trial
      for (const int id : missing) {
        layers_before.push_back(questions::LayersAbove(before.truth, id));
      }
      env.Checkpoint();
      int best = -1;
      double best_value = 0.0;
      bool best_is_current = false;  // the world is in the best trial's end state
      bool dirty = false;            // the world left the checkpoint
      for (size_t k = 0; k < candidates.size(); ++k) {
        if (dirty) env.Rollback();
        const PushResult r = env.Push(candidates[k].action);
        ++step.trials;
        best_is_current = false;
        if (!r.accepted) {
          failed.insert({candidates[k].occluder, candidates[k].action.direction});
          ++ep.refused;
          dirty = true;  // a refusal moves nothing, but an execution failure may have
          continue;
        }
        dirty = true;
        Observation o = env.Observe();
        const bool moved = OccluderMoved(r, before, o, candidates[k].occluder);
        if (!moved) failed.insert({candidates[k].occluder, candidates[k].action.direction});
        questions::SeenHistory s = seen;
        s.Add(o.truth);
        const std::vector<int> left = questions::MissingEvidence(program, initial, s);
        const bool answerable = left.empty();
        double value = moved ? 0.1 : 0.0;
        if (answerable) value += 10.0;
        for (size_t m = 0; m < missing.size(); ++m) {
          const int id = missing[m];
          value += std::max(0.0, VisibleFraction(o.truth, id) - VisibleFraction(before.truth, id));
          if (!std::binary_search(left.begin(), left.end(), id)) value += 2.0;
          // Digging counts before anything shows: layers taken off (or piled on) a buried object.
          value += options.layer_value * (layers_before[m] - questions::LayersAbove(o.truth, id));
        }
        if (best < 0 || value > best_value) {
          best = static_cast<int>(k);
          best_value = value;
          best_is_current = true;
          step.plan = candidates[k];
          step.result = r;
          after = std::move(o);
        }
        if (best == static_cast<int>(k) && answerable) break;
      }
      if (best < 0) {
        // Every candidate was refused (each is marked failed): re-plan without a step.
        if (dirty) env.Rollback();
        continue;
      }
      if (!best_is_current) {
        env.Rollback();
        step.result = env.Push(step.plan.action);
        after = env.Observe();
      }
    }
    if (on_observation) on_observation(static_cast<int>(ep.steps.size()) + 1);
    step.occluder_moved = OccluderMoved(step.result, before, *after, step.plan.occluder);
    if (!step.occluder_moved) failed.insert({step.plan.occluder, step.plan.action.direction});
    seen.Add(after->truth);
    ep.observations.push_back(std::move(*after));
    ep.actions.push_back(step.plan.action);
    ep.steps.push_back(step);
  }
  ep.answerable = questions::IsAnswerable(program, initial, seen);
  PushAction stop;
  stop.stop = true;
  ep.actions.push_back(stop);
  return ep;
}

}  // namespace mqa::oracle
