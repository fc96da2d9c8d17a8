#include "components/planner/learned/imitation_metrics.h"

#include <cmath>
#include <cstdlib>

namespace mqa::planner::learned {

double DistanceError(int gx_a, int gy_a, int gx_b, int gy_b) {
  // (8 gx + 4) - (8 gx' + 4) = 8 (gx - gx').
  const double du = 8.0 * (gx_a - gx_b), dv = 8.0 * (gy_a - gy_b);
  return std::sqrt(du * du + dv * dv) / 224.0;
}

double AngleError(int direction_a, int direction_b) {
  int d = std::abs(direction_a - direction_b) % kDirections;
  if (d > kDirections / 2) d = kDirections - d;
  return d * 45.0 / 180.0;
}

void ImitationMetrics::Add(const PlannerAction& oracle, int pred_gx, int pred_gy,
                           int pred_direction, bool pred_stop) {
  ++steps;
  if (pred_stop == oracle.stop) ++stop_correct;
  if (oracle.stop) return;
  ++push_steps;
  dis_e_sum += DistanceError(pred_gx, pred_gy, oracle.grid_x, oracle.grid_y);
  a_e_sum += AngleError(pred_direction, oracle.direction);
  if (pred_direction == oracle.direction) ++direction_correct;
  if (pred_gx == oracle.grid_x && pred_gy == oracle.grid_y) ++cell_correct;
}

void ImitationMetrics::Merge(const ImitationMetrics& o) {
  episodes += o.episodes;
  steps += o.steps;
  push_steps += o.push_steps;
  dis_e_sum += o.dis_e_sum;
  a_e_sum += o.a_e_sum;
  stop_correct += o.stop_correct;
  direction_correct += o.direction_correct;
  cell_correct += o.cell_correct;
}

}  // namespace mqa::planner::learned
