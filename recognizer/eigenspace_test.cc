#include "recognizer/eigenspace.h"

#include <random>

#include <gtest/gtest.h>

namespace vidx {
namespace {

// Samples x = mu + U c, with U an orthonormal n x 3 basis and c of standard
// deviations 5, 2 and 0.5: PCA must recover span(U), the mean, and put all of
// the variance in three eigenvectors.
struct LowRankSource {
  Eigen::MatrixXf basis;
  Eigen::VectorXf mean;
  std::vector<Eigen::MatrixXf> samples;
};

LowRankSource MakeSource(int n, int num_samples, int frames, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> normal(0, 1);
  Eigen::MatrixXf random(n, 3);
  for (int i = 0; i < random.size(); ++i) random.data()[i] = normal(rng);
  LowRankSource source;
  source.basis = Eigen::HouseholderQR<Eigen::MatrixXf>(random).householderQ() * Eigen::MatrixXf::Identity(n, 3);
  source.mean = Eigen::VectorXf::Constant(n, 0.3f);
  const float sigma[3] = {5, 2, 0.5};
  for (int s = 0; s < num_samples; ++s) {
    Eigen::MatrixXf sample(n, frames);
    for (int t = 0; t < frames; ++t) {
      Eigen::Vector3f c(sigma[0] * normal(rng), sigma[1] * normal(rng), sigma[2] * normal(rng));
      sample.col(t) = source.mean + source.basis * c;
    }
    source.samples.push_back(sample);
  }
  return source;
}

void ExpectRecovers(const LowRankSource& source, const Eigenspace& space) {
  ASSERT_EQ(space.size(), 3);  // m = 10 asked, clamped to the rank.
  // Singular values of U^T Phi are the cosines of the principal angles: all 1.
  const Eigen::MatrixXf cross = source.basis.transpose() * space.basis;
  const Eigen::VectorXf cosines = Eigen::JacobiSVD<Eigen::MatrixXf>(cross).singularValues();
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(cosines[i], 1.0f, 1e-4);
  // Orthonormal basis.
  EXPECT_LT((space.basis.transpose() * space.basis - Eigen::MatrixXf::Identity(3, 3)).norm(), 1e-4);
  // All the variance in 3 eigenvectors, most of it in the first.
  EXPECT_NEAR(space.VarianceShare(3), 1.0, 1e-6);
  EXPECT_GT(space.VarianceShare(1), 0.75);
  EXPECT_LT(space.VarianceShare(1), 0.95);
  // Reconstruction of a sample from its projection is exact.
  const Eigen::MatrixXf& sample = source.samples.front();
  const Eigen::MatrixXf y = Project(space, sample);
  const Eigen::MatrixXf back = (space.basis * y).colwise() + space.mean;
  EXPECT_LT((back - sample).norm() / sample.norm(), 1e-4);
}

// N = 8 samples x L = 4 = 32 columns < n = 60: the Gram-matrix path.
TEST(EigenspaceTest, RecoversLowRankSourceThroughGramMatrix) {
  const LowRankSource source = MakeSource(60, 8, 20, 1);
  EigenspaceOptions options;
  options.frames_per_sample = 4;
  options.eigenvectors = 10;
  ExpectRecovers(source, ComputeEigenspace(source.samples, options));
}

// N = 40 x 12 = 480 columns > n = 30: the covariance path.
TEST(EigenspaceTest, RecoversLowRankSourceThroughCovariance) {
  const LowRankSource source = MakeSource(30, 40, 15, 2);
  EigenspaceOptions options;
  options.frames_per_sample = 12;
  options.eigenvectors = 10;
  ExpectRecovers(source, ComputeEigenspace(source.samples, options));
}

TEST(EigenspaceTest, EvenlySpacedIndices) {
  EXPECT_EQ(EvenlySpacedIndices(12, 4), (std::vector<int>{0, 4, 7, 11}));
  EXPECT_EQ(EvenlySpacedIndices(3, 5), (std::vector<int>{0, 1, 1, 2, 2}));
  EXPECT_EQ(EvenlySpacedIndices(9, 1), (std::vector<int>{4}));
}

}  // namespace
}  // namespace vidx
