// Optimal rectangular linear assignment (the Hungarian problem), solved by
// shortest augmenting paths with dual potentials (Kuhn 1955; Munkres 1957;
// Jonker & Volgenant 1987) in O(n^2 m) time for an n x m matrix, n <= m.
//
// Used by the evaluation metrics (CLEAR MOT, identity, HOTA) and available to
// any component that must pair two sets at minimum total cost.
#pragma once

#include <limits>
#include <vector>

namespace vidx {

// Marks a pair that must never be assigned.
inline constexpr double kForbiddenCost = std::numeric_limits<double>::infinity();

// A dense rows x cols matrix of costs, row-major. Entries are finite or
// kForbiddenCost; NaN and -infinity are rejected by SolveLinearAssignment.
class CostMatrix {
 public:
  CostMatrix() = default;
  // A rows x cols matrix with every entry set to `fill`. rows, cols >= 0.
  CostMatrix(int rows, int cols, double fill = 0);

  int rows() const { return rows_; }
  int cols() const { return cols_; }
  // Entry (row, col); indices are checked (VIDX_CHECK).
  double& operator()(int row, int col);
  double operator()(int row, int col) const;
  void Forbid(int row, int col) { (*this)(row, col) = kForbiddenCost; }
  bool IsForbidden(int row, int col) const { return (*this)(row, col) == kForbiddenCost; }

 private:
  int rows_ = 0;
  int cols_ = 0;
  std::vector<double> values_;
};

struct LinearAssignment {
  std::vector<int> col_of_row;  // Size rows; the column assigned to each row, -1 if none.
  std::vector<int> row_of_col;  // Size cols; the row assigned to each column, -1 if none.
  double total_cost = 0;        // Sum of the costs of the assigned pairs.
  int num_assigned = 0;         // Number of assigned pairs.
};

// Minimum-cost assignment of rows to columns, each row and column used at most
// once. Without forbidden pairs exactly min(rows, cols) pairs are assigned
// (as scipy.optimize.linear_sum_assignment does). With forbidden pairs, the
// result assigns as many allowed pairs as possible and, among all assignments
// with that many pairs, has minimum total cost; rows and columns left over stay
// at -1. Negate the costs to maximise a score instead.
//
// Ties between equally good assignments are broken deterministically (the same
// input gives the same output) but in no documented order. Costs should stay
// within about 1e12 of each other in magnitude for the sums to be exact enough.
// A NaN or -infinity entry is a bug: VIDX_CHECK throws.
LinearAssignment SolveLinearAssignment(const CostMatrix& cost);

}  // namespace vidx
