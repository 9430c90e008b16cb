#include "core/linear_assignment.h"

#include <algorithm>
#include <cmath>

#include "core/check.h"

namespace vidx {

CostMatrix::CostMatrix(int rows, int cols, double fill) : rows_(rows), cols_(cols) {
  VIDX_CHECK(rows >= 0 && cols >= 0) << "rows=" << rows << " cols=" << cols;
  values_.assign(static_cast<size_t>(rows) * static_cast<size_t>(cols), fill);
}

double& CostMatrix::operator()(int row, int col) {
  VIDX_CHECK(row >= 0 && row < rows_ && col >= 0 && col < cols_)
      << "(" << row << ", " << col << ") outside " << rows_ << "x" << cols_;
  return values_[static_cast<size_t>(row) * cols_ + col];
}

double CostMatrix::operator()(int row, int col) const {
  VIDX_CHECK(row >= 0 && row < rows_ && col >= 0 && col < cols_)
      << "(" << row << ", " << col << ") outside " << rows_ << "x" << cols_;
  return values_[static_cast<size_t>(row) * cols_ + col];
}

namespace {

// Solves min sum_i c(i, col(i)) over injective col: rows -> cols for a dense,
// finite n x m matrix with n <= m (every row is assigned).
//
// Shortest augmenting paths with dual potentials u (rows) and v (columns):
// the reduced cost c(i,j) - u(i) - v(j) stays >= 0 and is 0 on matched pairs,
// so each new row is added by a Dijkstra search over reduced costs from that
// row to a free column (Jonker & Volgenant 1987), followed by flipping the
// path. Each of the n phases costs O(n m), hence O(n^2 m) in all.
// Column index 0 is a sentinel that holds the row being inserted; real columns
// are 1..m and real rows 1..n in this routine.
std::vector<int> SolveDense(const std::vector<double>& c, int n, int m) {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(n + 1, 0.0), v(m + 1, 0.0);
  std::vector<int> row_at(m + 1, 0);  // row_at[j]: row matched to column j, 0 if free.
  std::vector<int> parent(m + 1, 0);  // Previous column on the shortest path.
  std::vector<double> min_reduced(m + 1);
  std::vector<char> visited(m + 1);
  for (int i = 1; i <= n; ++i) {
    row_at[0] = i;
    int j0 = 0;
    std::fill(min_reduced.begin(), min_reduced.end(), inf);
    std::fill(visited.begin(), visited.end(), 0);
    do {
      visited[j0] = 1;
      const int i0 = row_at[j0];
      double delta = inf;
      int j1 = 0;
      for (int j = 1; j <= m; ++j) {
        if (visited[j]) continue;
        // Reduced cost of extending the path from row i0 to column j.
        const double reduced = c[static_cast<size_t>(i0 - 1) * m + (j - 1)] - u[i0] - v[j];
        if (reduced < min_reduced[j]) {
          min_reduced[j] = reduced;
          parent[j] = j0;
        }
        if (min_reduced[j] < delta) {
          delta = min_reduced[j];
          j1 = j;
        }
      }
      // Dual update: visited rows rise by delta, visited columns fall, so the
      // tree edges keep reduced cost 0 and column j1 joins the tree.
      for (int j = 0; j <= m; ++j) {
        if (visited[j]) {
          u[row_at[j]] += delta;
          v[j] -= delta;
        } else {
          min_reduced[j] -= delta;
        }
      }
      j0 = j1;
    } while (row_at[j0] != 0);
    // Flip the augmenting path back to the sentinel.
    do {
      const int j1 = parent[j0];
      row_at[j0] = row_at[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  std::vector<int> col_of_row(n, -1);
  for (int j = 1; j <= m; ++j) {
    if (row_at[j] != 0) col_of_row[row_at[j] - 1] = j - 1;
  }
  return col_of_row;
}

}  // namespace

LinearAssignment SolveLinearAssignment(const CostMatrix& cost) {
  const int rows = cost.rows();
  const int cols = cost.cols();
  LinearAssignment result;
  result.col_of_row.assign(rows, -1);
  result.row_of_col.assign(cols, -1);
  if (rows == 0 || cols == 0) return result;

  // Forbidden pairs become a finite penalty M so large that using one more of
  // them always costs more than any change in the allowed pairs: with K =
  // min(rows, cols) pairs and |c| <= A on allowed pairs, any two sums of
  // allowed costs differ by less than 2*K*A, so M = 2*K*A + 1 makes the
  // solver first minimise the number of forbidden pairs (= maximise allowed
  // pairs), then the cost. Forbidden pairs are dropped from the result.
  double max_abs = 0;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const double x = cost(r, c);
      VIDX_CHECK(!std::isnan(x) && x != -kForbiddenCost)
          << "cost(" << r << ", " << c << ") = " << x << " must be finite or kForbiddenCost";
      if (x != kForbiddenCost) max_abs = std::max(max_abs, std::abs(x));
    }
  }
  const int k = std::min(rows, cols);
  const double penalty = 2.0 * k * max_abs + 1.0;

  // The dense solver wants n <= m: transpose when there are more rows.
  const bool transpose = rows > cols;
  const int n = transpose ? cols : rows;
  const int m = transpose ? rows : cols;
  std::vector<double> dense(static_cast<size_t>(n) * m);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < m; ++j) {
      const double x = transpose ? cost(j, i) : cost(i, j);
      dense[static_cast<size_t>(i) * m + j] = (x == kForbiddenCost) ? penalty : x;
    }
  }
  const std::vector<int> match = SolveDense(dense, n, m);
  for (int i = 0; i < n; ++i) {
    const int j = match[i];
    if (j < 0) continue;
    const int r = transpose ? j : i;
    const int c = transpose ? i : j;
    if (cost.IsForbidden(r, c)) continue;
    result.col_of_row[r] = c;
    result.row_of_col[c] = r;
    result.total_cost += cost(r, c);
    ++result.num_assigned;
  }
  return result;
}

}  // namespace vidx
