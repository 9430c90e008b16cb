#include "core/linear_assignment.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "core/check.h"

namespace vidx {
namespace {

// Best (most allowed pairs, then least cost) over every injective map of the
// smaller side into the larger one, by enumerating permutations.
struct Optimum {
  int num_assigned = 0;
  double total_cost = 0;
};

Optimum BruteForce(const CostMatrix& cost) {
  const bool transpose = cost.rows() > cost.cols();
  const int n = transpose ? cost.cols() : cost.rows();
  const int m = transpose ? cost.rows() : cost.cols();
  auto at = [&](int i, int j) { return transpose ? cost(j, i) : cost(i, j); };
  std::vector<int> perm(m);
  std::iota(perm.begin(), perm.end(), 0);
  Optimum best;
  bool first = true;
  do {
    Optimum here;
    for (int i = 0; i < n; ++i) {
      const double x = at(i, perm[i]);
      if (x == kForbiddenCost) continue;
      ++here.num_assigned;
      here.total_cost += x;
    }
    if (first || here.num_assigned > best.num_assigned ||
        (here.num_assigned == best.num_assigned && here.total_cost < best.total_cost)) {
      best = here;
      first = false;
    }
  } while (std::next_permutation(perm.begin(), perm.end()));
  return best;
}

// The result is a valid matching that uses no forbidden pair and whose
// reported totals match its pairs.
void ExpectConsistent(const CostMatrix& cost, const LinearAssignment& a) {
  ASSERT_EQ(a.col_of_row.size(), static_cast<size_t>(cost.rows()));
  ASSERT_EQ(a.row_of_col.size(), static_cast<size_t>(cost.cols()));
  int count = 0;
  double sum = 0;
  for (int r = 0; r < cost.rows(); ++r) {
    const int c = a.col_of_row[r];
    if (c < 0) continue;
    ASSERT_LT(c, cost.cols());
    EXPECT_EQ(a.row_of_col[c], r);
    EXPECT_FALSE(cost.IsForbidden(r, c));
    ++count;
    sum += cost(r, c);
  }
  for (int c = 0; c < cost.cols(); ++c) {
    if (a.row_of_col[c] >= 0) {
      EXPECT_EQ(a.col_of_row[a.row_of_col[c]], c);
    }
  }
  EXPECT_EQ(count, a.num_assigned);
  EXPECT_DOUBLE_EQ(sum, a.total_cost);
}

TEST(LinearAssignmentTest, ThreeByThreeByHand) {
  // Rows x cols:  4 1 3 / 2 0 5 / 3 2 2. Of the 6 permutations the costs are
  // (c0,c1,c2)=4+0+2=6, (c0,c2,c1)=4+5+2=11, (c1,c0,c2)=1+2+2=5,
  // (c1,c2,c0)=1+5+3=9, (c2,c0,c1)=3+2+2=7, (c2,c1,c0)=3+0+3=6: the unique
  // optimum is 5 with row0->col1, row1->col0, row2->col2.
  CostMatrix cost(3, 3);
  const double values[3][3] = {{4, 1, 3}, {2, 0, 5}, {3, 2, 2}};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) cost(r, c) = values[r][c];
  const LinearAssignment a = SolveLinearAssignment(cost);
  ExpectConsistent(cost, a);
  EXPECT_EQ(a.num_assigned, 3);
  EXPECT_DOUBLE_EQ(a.total_cost, 5);
  EXPECT_EQ(a.col_of_row, (std::vector<int>{1, 0, 2}));
}

TEST(LinearAssignmentTest, RectangularAssignsTheSmallerSide) {
  // 2 rows, 4 cols: row0 is cheapest at col3 (1), row1 at col3 too (0) but
  // next at col1 (2). Options: r0c3+r1c1 = 1+2 = 3, r0c0+r1c3 = 5+0 = 5:
  // the optimum is 3.
  CostMatrix cost(2, 4);
  const double values[2][4] = {{5, 9, 8, 1}, {7, 2, 9, 0}};
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 4; ++c) cost(r, c) = values[r][c];
  const LinearAssignment a = SolveLinearAssignment(cost);
  ExpectConsistent(cost, a);
  EXPECT_EQ(a.col_of_row, (std::vector<int>{3, 1}));
  EXPECT_EQ(a.row_of_col, (std::vector<int>{-1, 1, -1, 0}));
  EXPECT_DOUBLE_EQ(a.total_cost, 3);

  // The same problem transposed (4 rows, 2 cols) has the same optimum.
  CostMatrix t(4, 2);
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 4; ++c) t(c, r) = values[r][c];
  const LinearAssignment b = SolveLinearAssignment(t);
  ExpectConsistent(t, b);
  EXPECT_EQ(b.row_of_col, (std::vector<int>{3, 1}));
  EXPECT_DOUBLE_EQ(b.total_cost, 3);
}

TEST(LinearAssignmentTest, ForbiddenPairsMaximiseAllowedPairsFirst) {
  // 1 2 / X 100: the only way to assign two allowed pairs is r0c0 + r1c1 =
  // 101, which beats the cheaper single pair r0c0 = 1.
  CostMatrix cost(2, 2);
  cost(0, 0) = 1;
  cost(0, 1) = 2;
  cost.Forbid(1, 0);
  cost(1, 1) = 100;
  const LinearAssignment a = SolveLinearAssignment(cost);
  ExpectConsistent(cost, a);
  EXPECT_EQ(a.num_assigned, 2);
  EXPECT_DOUBLE_EQ(a.total_cost, 101);

  // X X / X 3: one pair is possible.
  CostMatrix sparse(2, 2, kForbiddenCost);
  sparse(1, 1) = 3;
  const LinearAssignment b = SolveLinearAssignment(sparse);
  EXPECT_EQ(b.col_of_row, (std::vector<int>{-1, 1}));
  EXPECT_DOUBLE_EQ(b.total_cost, 3);

  // Two rows compete for one column: the cheaper row wins (10 vs 1).
  CostMatrix compete(2, 1);
  compete(0, 0) = 10;
  compete(1, 0) = 1;
  EXPECT_EQ(SolveLinearAssignment(compete).row_of_col, (std::vector<int>{1}));
}

TEST(LinearAssignmentTest, EmptyAndAllForbidden) {
  EXPECT_EQ(SolveLinearAssignment(CostMatrix(0, 3)).num_assigned, 0);
  EXPECT_EQ(SolveLinearAssignment(CostMatrix(3, 0)).row_of_col.size(), 0u);
  const LinearAssignment a = SolveLinearAssignment(CostMatrix(3, 2, kForbiddenCost));
  EXPECT_EQ(a.num_assigned, 0);
  EXPECT_EQ(a.col_of_row, (std::vector<int>{-1, -1, -1}));
}

TEST(LinearAssignmentTest, RejectsNaN) {
  CostMatrix cost(1, 1, std::numeric_limits<double>::quiet_NaN());
  EXPECT_THROW(SolveLinearAssignment(cost), CheckError);
  EXPECT_THROW(cost(1, 0), CheckError);
}

TEST(LinearAssignmentTest, MatchesBruteForceOnRandomMatrices) {
  // 600 random matrices up to 6x6 with small integer costs (many ties),
  // negative costs, and about 30% forbidden pairs in half of them.
  std::mt19937 rng(12345);
  std::uniform_int_distribution<int> size(1, 6);
  std::uniform_int_distribution<int> value(-5, 20);
  std::uniform_real_distribution<double> unit(0, 1);
  for (int trial = 0; trial < 600; ++trial) {
    const int rows = size(rng);
    const int cols = size(rng);
    const bool with_forbidden = trial % 2 == 1;
    CostMatrix cost(rows, cols);
    for (int r = 0; r < rows; ++r) {
      for (int c = 0; c < cols; ++c) {
        cost(r, c) = (with_forbidden && unit(rng) < 0.3) ? kForbiddenCost : value(rng);
      }
    }
    const LinearAssignment a = SolveLinearAssignment(cost);
    const Optimum best = BruteForce(cost);
    SCOPED_TRACE(testing::Message() << "trial " << trial << " " << rows << "x" << cols);
    ExpectConsistent(cost, a);
    EXPECT_EQ(a.num_assigned, best.num_assigned);
    EXPECT_DOUBLE_EQ(a.total_cost, best.total_cost);
    if (!with_forbidden) {
      EXPECT_EQ(a.num_assigned, std::min(rows, cols));
    }
  }
}

}  // namespace
}  // namespace vidx
