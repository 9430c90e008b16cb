#include "recognizer/manifold_distance.h"

#include <cmath>

#include <gtest/gtest.h>

namespace vidx {
namespace {

Eigen::MatrixXf Points(std::initializer_list<std::initializer_list<float>> columns) {
  const int rows = static_cast<int>(columns.begin()->size());
  Eigen::MatrixXf m(rows, static_cast<int>(columns.size()));
  int c = 0;
  for (const auto& column : columns) {
    int r = 0;
    for (float v : column) m(r++, c) = v;
    ++c;
  }
  return m;
}

// A = {(1,0), (0,1)}, B = {(2,0)}: normalised B = {(1,0)}.
// d(A,B) = (|(1,0)-(1,0)| + |(0,1)-(1,0)|) / 2 = (0 + sqrt 2) / 2 = 0.70711,
// d(B,A) = 0, so D = 0.70711 (4.9, 4.10).
TEST(ManifoldDistanceTest, HandComputedSmallManifolds) {
  const Eigen::MatrixXf a = Points({{1, 0}, {0, 1}});
  const Eigen::MatrixXf b = Points({{2, 0}});
  EXPECT_NEAR(DirectedManifoldDistance(a, b), std::sqrt(2.0) / 2, 1e-6);
  EXPECT_NEAR(DirectedManifoldDistance(b, a), 0.0, 1e-6);
  EXPECT_NEAR(ManifoldDistance(a, b), std::sqrt(2.0) / 2, 1e-6);
  EXPECT_NEAR(ManifoldDistance(b, a), std::sqrt(2.0) / 2, 1e-6);
}

// A = {(1,0,0), (0,3,0), (0,0,1)}, B = {(1,1,0), (0,0,-5)}.
// Normalised B = {(s,s,0), (0,0,-1)}, s = 1/sqrt 2.
// From A: (1,0,0)->(s,s,0): |(1-s, -s, 0)| = sqrt(2 - 2s) = 0.76537 (vs sqrt 2 to the other);
//         (0,1,0)->(s,s,0): 0.76537; (0,0,1)->(0,0,-1): 2 vs (s,s,0): sqrt 2 -> 1.41421.
//   d(A,B) = (0.76537 + 0.76537 + 1.41421) / 3 = 0.98165.
// From B: (s,s,0) -> nearest (1,0,0) or (0,1,0): 0.76537; (0,0,-1) -> (1,0,0): sqrt 2.
//   d(B,A) = (0.76537 + 1.41421) / 2 = 1.08979.
TEST(ManifoldDistanceTest, HandComputedThreeDimensional) {
  const Eigen::MatrixXf a = Points({{1, 0, 0}, {0, 3, 0}, {0, 0, 1}});
  const Eigen::MatrixXf b = Points({{1, 1, 0}, {0, 0, -5}});
  const double near = std::sqrt(2 - std::sqrt(2.0));
  EXPECT_NEAR(DirectedManifoldDistance(a, b), (2 * near + std::sqrt(2.0)) / 3, 1e-5);
  EXPECT_NEAR(DirectedManifoldDistance(b, a), (near + std::sqrt(2.0)) / 2, 1e-5);
  EXPECT_NEAR(ManifoldDistance(a, b), 0.98165 + 1.08979, 1e-4);
}

TEST(ManifoldDistanceTest, InvariantToTemporalShiftAndPointOrder) {
  Eigen::MatrixXf a(5, 12), b(5, 9);
  for (int t = 0; t < 12; ++t) {
    for (int r = 0; r < 5; ++r) a(r, t) = std::sin(0.5f * t + r) + 0.1f * r;
  }
  for (int t = 0; t < 9; ++t) {
    for (int r = 0; r < 5; ++r) b(r, t) = std::cos(0.7f * t - r);
  }
  const double reference = ManifoldDistance(a, b);
  EXPECT_GT(reference, 0.1);
  // Temporal shift: a circular shift by 5 frames.
  Eigen::MatrixXf shifted(5, 12);
  for (int t = 0; t < 12; ++t) shifted.col(t) = a.col((t + 5) % 12);
  EXPECT_NEAR(ManifoldDistance(shifted, b), reference, 1e-6);
  // Any order: reversed and interleaved.
  Eigen::MatrixXf reversed = b.rowwise().reverse();
  EXPECT_NEAR(ManifoldDistance(a, reversed), reference, 1e-6);
  Eigen::MatrixXf permuted(5, 9);
  const int order[9] = {4, 0, 8, 2, 6, 1, 7, 3, 5};
  for (int t = 0; t < 9; ++t) permuted.col(t) = b.col(order[t]);
  EXPECT_NEAR(ManifoldDistance(shifted, permuted), reference, 1e-6);
  // Symmetry of (4.10), identity, and scale invariance of the points.
  EXPECT_NEAR(ManifoldDistance(b, a), reference, 1e-6);
  EXPECT_NEAR(ManifoldDistance(a, a), 0.0, 1e-3);
  EXPECT_NEAR(ManifoldDistance(3.0f * a, b), reference, 1e-5);
}

TEST(ManifoldDistanceTest, ZeroColumnsStayZero) {
  const Eigen::MatrixXf a = Points({{0, 0}, {3, 4}});
  const Eigen::MatrixXf unit = NormalizeColumns(a);
  EXPECT_FLOAT_EQ(unit(0, 0), 0);
  EXPECT_FLOAT_EQ(unit(0, 1), 0.6f);
  EXPECT_FLOAT_EQ(unit(1, 1), 0.8f);
}

}  // namespace
}  // namespace vidx
