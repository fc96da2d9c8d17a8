#pragma once
// Minimum-cost partial assignment of rows to columns (the Hungarian method, by
// dlib's max_cost_assignment). Rows may stay unassigned, and so may columns;
// each unassigned row and each unassigned column costs `unassigned_cost`, and a
// pair with an infinite (or NaN) cost is forbidden. The problem is padded to a
// square one of size rows + cols:
//
//              cols          rows (dummy)
//   rows   [ cost(i, j)  | unassigned on the diagonal, forbidden elsewhere ]
//   cols   [ unassigned on the diagonal, forbidden | 0                     ]
//
// dlib solves integer problems only: costs are quantised to 1e-6 (the result is
// optimal for the quantised costs). Pure C++, no DDS.

#include <vector>

namespace mqa::graph_store {

struct Assignment {
  std::vector<int> row_to_col;  // per row: its column, or -1 when unassigned
  std::vector<int> col_to_row;  // per column: its row, or -1
  double cost = 0;              // matched pairs plus unassigned rows and columns
};

// `cost` is rows x cols, row-major. Throws std::invalid_argument when its size
// is not rows * cols, or unassigned_cost is not finite and >= 0, or a finite
// cost is negative or above 1e6.
Assignment SolveAssignment(const std::vector<double>& cost, int rows, int cols,
                           double unassigned_cost);

}  // namespace mqa::graph_store
