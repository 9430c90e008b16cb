#include "recognizer/manifold_distance.h"

#include <algorithm>
#include <cmath>

#include "core/check.h"

namespace vidx {

Eigen::MatrixXf NormalizeColumns(const Eigen::MatrixXf& manifold) {
  Eigen::MatrixXf unit = manifold;
  for (Eigen::Index j = 0; j < unit.cols(); ++j) {
    const float norm = unit.col(j).norm();
    if (norm > 0) unit.col(j) /= norm;
  }
  return unit;
}

double DirectedDistanceNormalized(const Eigen::MatrixXf& a_unit, const Eigen::MatrixXf& b_unit) {
  VIDX_CHECK(a_unit.rows() == b_unit.rows()) << "manifolds of dimension " << a_unit.rows() << " and " << b_unit.rows();
  VIDX_CHECK(a_unit.cols() > 0 && b_unit.cols() > 0) << "empty manifold";
  // |a - b|^2 = |a|^2 + |b|^2 - 2 a.b for all pairs at once: one matrix product.
  const Eigen::VectorXf a2 = a_unit.colwise().squaredNorm().transpose();
  const Eigen::RowVectorXf b2 = b_unit.colwise().squaredNorm();
  const Eigen::MatrixXf dot = a_unit.transpose() * b_unit;  // l x h
  double sum = 0;
  for (Eigen::Index i = 0; i < dot.rows(); ++i) {
    const float nearest_sq = ((-2.0f * dot.row(i)).array() + b2.array() + a2[i]).minCoeff();
    sum += std::sqrt(std::max(0.0f, nearest_sq));
  }
  return sum / static_cast<double>(a_unit.cols());
}

double DirectedManifoldDistance(const Eigen::MatrixXf& a, const Eigen::MatrixXf& b) {
  return DirectedDistanceNormalized(NormalizeColumns(a), NormalizeColumns(b));
}

double ManifoldDistanceNormalized(const Eigen::MatrixXf& a_unit, const Eigen::MatrixXf& b_unit) {
  VIDX_CHECK(a_unit.rows() == b_unit.rows()) << "manifolds of dimension " << a_unit.rows() << " and " << b_unit.rows();
  VIDX_CHECK(a_unit.cols() > 0 && b_unit.cols() > 0) << "empty manifold";
  // One l x h table of squared distances serves both directions of (4.10):
  // row minima give d(A, B), column minima d(B, A).
  const Eigen::ArrayXf a2 = a_unit.colwise().squaredNorm().transpose().array();
  const Eigen::ArrayXf b2 = b_unit.colwise().squaredNorm().transpose().array();
  Eigen::ArrayXXf squared = (-2.0f * (a_unit.transpose() * b_unit)).array();
  squared.colwise() += a2;
  squared.rowwise() += b2.transpose();
  squared = squared.max(0.0f);
  const double d_ab = squared.rowwise().minCoeff().sqrt().cast<double>().mean();
  const double d_ba = squared.colwise().minCoeff().sqrt().cast<double>().mean();
  return d_ab + d_ba;
}

double ManifoldDistance(const Eigen::MatrixXf& a, const Eigen::MatrixXf& b) {
  return ManifoldDistanceNormalized(NormalizeColumns(a), NormalizeColumns(b));
}

}  // namespace vidx
