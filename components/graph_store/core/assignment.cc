#include "components/graph_store/core/assignment.h"

#include <dlib/optimization/max_cost_assignment.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace mqa::graph_store {

namespace {
constexpr double kScale = 1e6;    // quantisation of costs for dlib's integer solver
constexpr double kMaxCost = 1e6;  // largest finite pair or unassigned cost accepted
}  // namespace

Assignment SolveAssignment(const std::vector<double>& cost, int rows, int cols,
                           double unassigned_cost) {
  if (rows < 0 || cols < 0 || cost.size() != static_cast<size_t>(rows) * cols) {
    throw std::invalid_argument("assignment: cost has " + std::to_string(cost.size()) +
                                " entries, expected rows * cols");
  }
  if (!std::isfinite(unassigned_cost) || unassigned_cost < 0 || unassigned_cost > kMaxCost) {
    throw std::invalid_argument("assignment: unassigned_cost must be finite in [0, 1e6]");
  }
  for (double c : cost) {
    if (std::isfinite(c) && (c < 0 || c > kMaxCost)) {
      throw std::invalid_argument("assignment: a finite cost must lie in [0, 1e6], got " +
                                  std::to_string(c));
    }
  }
  Assignment result;
  result.row_to_col.assign(rows, -1);
  result.col_to_row.assign(cols, -1);
  const int n = rows + cols;
  if (n == 0) return result;
  // Integer costs; forbidden pairs cost more than every feasible solution
  // (leaving everything unassigned is always feasible).
  const long unassigned = std::lround(unassigned_cost * kScale);
  const long forbidden = (static_cast<long>(n) + 1) * (static_cast<long>(kMaxCost * kScale) + 1);
  dlib::matrix<long> m(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      long c = 0;
      if (i < rows && j < cols) {
        const double v = cost[static_cast<size_t>(i) * cols + j];
        c = std::isfinite(v) ? std::lround(v * kScale) : forbidden;
      } else if (i < rows) {
        c = (j - cols == i) ? unassigned : forbidden;
      } else if (j < cols) {
        c = (i - rows == j) ? unassigned : forbidden;
      }
      m(i, j) = -c;  // dlib maximises
    }
  }
  const std::vector<long> a = dlib::max_cost_assignment(m);
  // Read back the real pairs; count the unassigned ones.
  for (int i = 0; i < rows; ++i) {
    const int j = static_cast<int>(a[i]);
    if (j < cols && -m(i, j) < forbidden) {
      result.row_to_col[i] = j;
      result.col_to_row[j] = i;
      result.cost += cost[static_cast<size_t>(i) * cols + j];
    } else {
      result.cost += unassigned_cost;
    }
  }
  for (int j = 0; j < cols; ++j) {
    if (result.col_to_row[j] < 0) result.cost += unassigned_cost;
  }
  return result;
}

}  // namespace mqa::graph_store
