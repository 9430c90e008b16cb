#include "recognizer/eigenspace.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

#include "core/check.h"

namespace vidx {

double Eigenspace::VarianceShare(int k) const {
  const Eigen::Index count = std::min<Eigen::Index>(k <= 0 ? size() : k, eigenvalues.size());
  const double total = eigenvalues.sum();
  if (total <= 0) return 0;
  return eigenvalues.head(count).sum() / total;
}

std::vector<int> EvenlySpacedIndices(int frame_count, int samples) {
  VIDX_CHECK(frame_count > 0 && samples > 0) << frame_count << " frames, " << samples << " samples";
  std::vector<int> indices(samples);
  if (samples == 1) {
    indices[0] = (frame_count - 1) / 2;
    return indices;
  }
  for (int k = 0; k < samples; ++k) {
    indices[k] = static_cast<int>(std::lround(static_cast<double>(k) * (frame_count - 1) / (samples - 1)));
  }
  return indices;
}

Eigenspace ComputeEigenspace(const std::vector<Eigen::MatrixXf>& samples, const EigenspaceOptions& options) {
  VIDX_CHECK(!samples.empty()) << "no training samples";
  const Eigen::Index n = samples.front().rows();
  const int L = options.frames_per_sample;
  VIDX_CHECK(n > 0 && L > 0) << "n = " << n << ", L = " << L;

  // g's: L evenly spaced columns of every sample (§4.2.2.2).
  Eigen::MatrixXd X(n, static_cast<Eigen::Index>(samples.size()) * L);
  Eigen::Index column = 0;
  for (const Eigen::MatrixXf& sample : samples) {
    VIDX_CHECK(sample.rows() == n && sample.cols() > 0)
        << "sample of " << sample.rows() << "x" << sample.cols() << ", expected " << n << " rows";
    for (int t : EvenlySpacedIndices(static_cast<int>(sample.cols()), L)) {
      X.col(column++) = sample.col(t).cast<double>();
    }
  }
  // Grand mean mu, and X = [g - mu].
  const Eigen::VectorXd mean = X.rowwise().mean();
  X.colwise() -= mean;
  const Eigen::Index N = X.cols();

  // Eigen-decomposition of the scatter matrix (4.3) Sigma = X X^T, through the
  // smaller of Sigma (n x n) and the Gram matrix G = X^T X (N x N), which
  // share their nonzero eigenvalues: G v = lambda v  =>  Sigma (X v) = lambda (X v).
  Eigen::VectorXd values;
  Eigen::MatrixXd vectors;
  const bool gram = N < n;
  {
    const Eigen::MatrixXd S = gram ? Eigen::MatrixXd(X.transpose() * X) : Eigen::MatrixXd(X * X.transpose());
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(S);
    VIDX_CHECK(solver.info() == Eigen::Success) << "eigen-decomposition failed";
    // Eigen returns increasing eigenvalues; reverse to decreasing.
    values = solver.eigenvalues().reverse();
    vectors = solver.eigenvectors().rowwise().reverse();
  }
  // Nonzero eigenvalues: relative to the largest, as rounding leaves tiny ones.
  const double largest = values.size() > 0 ? std::max(values[0], 0.0) : 0.0;
  const double tolerance = largest * 1e-10 * static_cast<double>(std::max(n, N));
  Eigen::Index rank = 0;
  while (rank < values.size() && values[rank] > tolerance) ++rank;

  Eigenspace space;
  space.mean = mean.cast<float>();
  const Eigen::Index m = std::max<Eigen::Index>(1, std::min<Eigen::Index>(options.eigenvectors, rank));
  space.eigenvalues = values.head(std::max<Eigen::Index>(rank, m)).cwiseMax(0.0);
  Eigen::MatrixXd basis(n, m);
  for (Eigen::Index i = 0; i < m; ++i) {
    Eigen::VectorXd phi;
    if (i >= rank) {
      phi = Eigen::VectorXd::Zero(n);  // Degenerate training data (all columns equal).
      phi[i % n] = 1.0;
    } else if (gram) {
      // phi_i = X v_i / sqrt(lambda_i) has unit length since |X v|^2 = v^T G v = lambda.
      phi = X * vectors.col(i) / std::sqrt(values[i]);
    } else {
      phi = vectors.col(i);
    }
    phi.normalize();
    // Deterministic sign: the largest-magnitude component is positive.
    Eigen::Index arg = 0;
    phi.cwiseAbs().maxCoeff(&arg);
    if (phi[arg] < 0) phi = -phi;
    basis.col(i) = phi;
  }
  space.basis = basis.cast<float>();
  return space;
}

Eigen::MatrixXf Project(const Eigenspace& eigenspace, const Eigen::MatrixXf& samples) {
  VIDX_CHECK(samples.rows() == eigenspace.mean.size())
      << "samples have " << samples.rows() << " rows, eigenspace " << eigenspace.mean.size();
  // (4.8): Y = Phi^T (S - mu).
  return eigenspace.basis.transpose() * (samples.colwise() - eigenspace.mean);
}

}  // namespace vidx
