// Principal component analysis of feature images and reference manifolds,
// thesis §4.2.2.
//
// Training (§4.2.2.2): from each of the a x s training samples S_ij (an
// n x T_ij matrix of stacked, normalised feature images) L evenly spaced
// columns g are taken; the grand mean mu of all g is subtracted and the
// columns form X (n x N, N = asL). The first m eigenvectors Phi of the
// scatter matrix X X^T (4.3) span the eigenspace; a sample projects to the
// manifold Y_ij = Phi^T (S_ij - mu) (4.8).
#pragma once

#include <vector>

#include <Eigen/Dense>

#include "recognizer/recognizer_options.h"

namespace vidx {

struct Eigenspace {
  Eigen::VectorXf mean;         // mu, n values.
  Eigen::MatrixXf basis;        // Phi, n x m, orthonormal columns, by decreasing eigenvalue.
  Eigen::VectorXd eigenvalues;  // Every nonzero eigenvalue of X X^T, decreasing (>= m of them).

  int dimension() const { return static_cast<int>(mean.size()); }  // n
  int size() const { return static_cast<int>(basis.cols()); }      // m
  // Share of the variance the first k eigenvectors capture,
  // sum_{i<=k} lambda_i / sum lambda (Figure 4.7(b)); k <= 0 means m.
  double VarianceShare(int k = 0) const;
};

// L indices evenly spaced over [0, T): round(k (T-1) / (L-1)), k = 0..L-1
// (the middle frame when L = 1). Indices repeat when T < L. T must be > 0.
std::vector<int> EvenlySpacedIndices(int frame_count, int samples);

// Computes the eigenspace of the training samples (each n x T_ij, T_ij > 0,
// all with the same n; at least one sample). m is clamped to the rank of X
// (at least 1). Solved with Eigen's SelfAdjointEigenSolver on the smaller of
// X X^T (n x n) and the Gram matrix X^T X (N x N, eigenvectors mapped back by
// phi = X v / sqrt(lambda)). Preconditions are checked (vidx::CheckError).
Eigenspace ComputeEigenspace(const std::vector<Eigen::MatrixXf>& samples, const EigenspaceOptions& options);

// (4.8): Y = Phi^T (S - mu), an m x T manifold. S must have n rows.
Eigen::MatrixXf Project(const Eigenspace& eigenspace, const Eigen::MatrixXf& samples);

}  // namespace vidx
