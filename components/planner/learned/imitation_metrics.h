#pragma once
// The paper's imitation errors (Table III), pure arithmetic.
//   dis_e = |predicted push centre - oracle push centre| in pixels / 224, where grid cell
//           (gx, gy) is pixel (8 gx + 4, 8 gy + 4);
//   a_e   = angle between the two push directions / 180 degrees (direction d is 45 d degrees).
// Both are averaged over the steps where the oracle pushes (a stop has no centre or direction);
// there the prediction's centre is the argmax of the x and y heads and its direction the argmax
// over the eight directions (the stop class left out), so a predicted stop still has an error.
// Stop accuracy is over every step: (predicted class == stop) == (oracle stops).

#include <string>

#include "components/planner/learned/episode_reader.h"

namespace mqa::planner::learned {

double DistanceError(int gx_a, int gy_a, int gx_b, int gy_b);
double AngleError(int direction_a, int direction_b);

struct ImitationMetrics {
  int episodes = 0;
  int steps = 0;       // every step (pushes and the final stops)
  int push_steps = 0;  // steps where the oracle pushes
  double dis_e_sum = 0, a_e_sum = 0;
  int stop_correct = 0;       // over every step
  int direction_correct = 0;  // exact direction on push steps
  int cell_correct = 0;       // exact cell on push steps

  // One step: the oracle's action and the prediction (cell argmaxes, direction argmax over
  // 0..7, and whether the 9-way head's argmax is the stop class).
  void Add(const PlannerAction& oracle, int pred_gx, int pred_gy, int pred_direction,
           bool pred_stop);
  void Merge(const ImitationMetrics& o);
  double dis_e() const { return push_steps ? dis_e_sum / push_steps : 0.0; }
  double a_e() const { return push_steps ? a_e_sum / push_steps : 0.0; }
  double stop_accuracy() const { return steps ? double(stop_correct) / steps : 0.0; }
  double direction_accuracy() const {
    return push_steps ? double(direction_correct) / push_steps : 0.0;
  }
  double cell_accuracy() const { return push_steps ? double(cell_correct) / push_steps : 0.0; }
};

}  // namespace mqa::planner::learned
