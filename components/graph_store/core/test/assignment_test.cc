// SolveAssignment against brute force on random small problems, and its errors.

#include "components/graph_store/core/assignment.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "components/common/random/random.h"

namespace mqa::graph_store {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The optimum over every partial matching (rows in order, each takes a free column or none).
double BruteForce(const std::vector<double>& cost, int rows, int cols, double unassigned, int row,
                  std::vector<bool>& used) {
  if (row == rows) {
    double c = 0;
    for (int j = 0; j < cols; ++j) c += used[j] ? 0 : unassigned;
    return c;
  }
  double best = unassigned + BruteForce(cost, rows, cols, unassigned, row + 1, used);
  for (int j = 0; j < cols; ++j) {
    const double c = cost[row * cols + j];
    if (used[j] || !std::isfinite(c)) continue;
    used[j] = true;
    best = std::min(best, c + BruteForce(cost, rows, cols, unassigned, row + 1, used));
    used[j] = false;
  }
  return best;
}

TEST(AssignmentTest, MatchesBruteForceOnRandomProblems) {
  Rng rng(11);
  for (int trial = 0; trial < 300; ++trial) {
    const int rows = static_cast<int>(rng.UniformInt(0, 5));
    const int cols = static_cast<int>(rng.UniformInt(0, 5));
    const double unassigned = rng.Uniform(0.1, 3.0);
    std::vector<double> cost(rows * cols);
    for (double& c : cost) c = rng.Bernoulli(0.2) ? kInf : rng.Uniform(0.0, 5.0);
    const Assignment a = SolveAssignment(cost, rows, cols, unassigned);
    std::vector<bool> used(cols, false);
    const double best = BruteForce(cost, rows, cols, unassigned, 0, used);
    EXPECT_NEAR(a.cost, best, 1e-4) << "trial " << trial;
    // The result is a consistent matching that uses no forbidden pair.
    double recomputed = 0;
    for (int i = 0; i < rows; ++i) {
      const int j = a.row_to_col[i];
      if (j < 0) {
        recomputed += unassigned;
        continue;
      }
      EXPECT_EQ(a.col_to_row[j], i);
      EXPECT_TRUE(std::isfinite(cost[i * cols + j]));
      recomputed += cost[i * cols + j];
    }
    for (int j = 0; j < cols; ++j) recomputed += a.col_to_row[j] < 0 ? unassigned : 0;
    EXPECT_NEAR(recomputed, a.cost, 1e-9);
  }
}

TEST(AssignmentTest, PrefersLeavingUnassignedOverExpensivePairs) {
  // Pair (0, 0) costs 5 > 2 * 1: both stay unassigned; (1, 1) costs 0.5: matched.
  const Assignment a = SolveAssignment({5, kInf, kInf, 0.5}, 2, 2, 1.0);
  EXPECT_EQ(a.row_to_col, (std::vector<int>{-1, 1}));
  EXPECT_DOUBLE_EQ(a.cost, 2.5);
}

TEST(AssignmentTest, BadInputThrows) {
  EXPECT_THROW(SolveAssignment({1, 2, 3}, 2, 2, 1.0), std::invalid_argument);
  EXPECT_THROW(SolveAssignment({1}, 1, 1, -1.0), std::invalid_argument);
  EXPECT_THROW(SolveAssignment({-1}, 1, 1, 1.0), std::invalid_argument);
  EXPECT_THROW(SolveAssignment({1}, 1, 1, std::nan("")), std::invalid_argument);
}

}  // namespace
}  // namespace mqa::graph_store
