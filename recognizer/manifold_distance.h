// Distance between two manifolds in eigenspace, thesis §4.2.3.1.
//
// A manifold is an m x T matrix whose columns are points (one per feature
// image). With unit-normalised points,
//   d(A, B) = 1/l sum_i min_j | a_i/|a_i| - b_j/|b_j| |          (4.9)
//   D(A, B) = d(A, B) + d(B, A)                                   (4.10)
// Both ignore the order of the points, hence are invariant to temporal shift.
// A zero column has no direction and is left as the zero vector.
#pragma once

#include <Eigen/Dense>

namespace vidx {

// Returns A with every column scaled to unit length (zero columns stay zero).
Eigen::MatrixXf NormalizeColumns(const Eigen::MatrixXf& manifold);

// (4.9) on manifolds whose columns are already unit length (NormalizeColumns),
// the fast path for repeated comparisons. Both must have the same number of
// rows and at least one column.
double DirectedDistanceNormalized(const Eigen::MatrixXf& a_unit, const Eigen::MatrixXf& b_unit);

// (4.9): the mean over A's points of the distance to the nearest point of B.
double DirectedManifoldDistance(const Eigen::MatrixXf& a, const Eigen::MatrixXf& b);

// (4.10): the symmetric distance d(A, B) + d(B, A), in [0, 4].
double ManifoldDistance(const Eigen::MatrixXf& a, const Eigen::MatrixXf& b);
double ManifoldDistanceNormalized(const Eigen::MatrixXf& a_unit, const Eigen::MatrixXf& b_unit);

}  // namespace vidx
