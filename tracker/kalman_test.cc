#include "tracker/kalman.h"

#include <gtest/gtest.h>

#include "tracker/camera.h"

namespace vidx {
namespace {

TEST(KalmanTest, ProcessNoiseIsThesisQ) {
  // dt = 0.5 s, q = 2: A = [0.125/3 0.125; 0.125 0.5], Q = 2 [A 0; 0 A].
  const Eigen::Matrix4d q = ProcessNoise(0.5, 2.0);
  EXPECT_DOUBLE_EQ(q(0, 0), 2 * 0.125 / 3);
  EXPECT_DOUBLE_EQ(q(0, 1), 2 * 0.125);
  EXPECT_DOUBLE_EQ(q(1, 1), 2 * 0.5);
  EXPECT_DOUBLE_EQ(q(2, 3), 2 * 0.125);
  EXPECT_DOUBLE_EQ(q(0, 2), 0);
  const Eigen::Matrix4d f = TransitionMatrix(0.5);
  EXPECT_DOUBLE_EQ(f(0, 1), 0.5);
  EXPECT_DOUBLE_EQ(f(2, 3), 0.5);
  EXPECT_DOUBLE_EQ(f(1, 0), 0);
}

TEST(KalmanTest, LinearFilterConvergesToConstantVelocity) {
  KalmanCovariance p = KalmanCovariance::Identity() * 100;
  KalmanFilter filter(KalmanState::Zero(), p);
  // Truth: u = 10 + 30 t, v = 50 - 12 t, sampled at 10 Hz without noise.
  for (int i = 1; i <= 60; ++i) {
    filter.Predict(0.1, 10.0);
    const double t = 0.1 * i;
    filter.UpdateLinear({10 + 30 * t, 50 - 12 * t}, 1.0);
  }
  EXPECT_NEAR(filter.state()(1), 30, 0.3);  // 1%.
  EXPECT_NEAR(filter.state()(3), -12, 0.12);
  EXPECT_NEAR(filter.state()(0), 10 + 30 * 6.0, 0.5);
}

TEST(KalmanTest, ValidationGateRejectsFarMeasurements) {
  // P = diag(4, 1, 9, 1), R = 1: S = diag(5, 10) for H = [1 0 0 0; 0 0 1 0].
  KalmanCovariance p = KalmanCovariance::Zero();
  p.diagonal() << 4, 1, 9, 1;
  const KalmanState x(10, 1, 20, -1);
  KalmanFilter filter(x, p);
  // Innovation (5, 10): d^2 = 25/5 + 100/10 = 15 > 13.8, not applied.
  EXPECT_FALSE(filter.UpdateLinear({15, 30}, 1.0, 13.8));
  EXPECT_DOUBLE_EQ(filter.last_innovation_sq(), 15.0);
  EXPECT_EQ(filter.state(), x);
  EXPECT_EQ(filter.covariance(), p);
  // Innovation (2, 3): d^2 = 4/5 + 9/10 = 1.7, applied; x = x + P H^T S^-1 v.
  EXPECT_TRUE(filter.UpdateLinear({12, 23}, 1.0, 13.8));
  EXPECT_NEAR(filter.last_innovation_sq(), 1.7, 1e-12);
  EXPECT_NEAR(filter.state()(0), 10 + 4.0 / 5 * 2, 1e-12);
  EXPECT_NEAR(filter.state()(2), 20 + 9.0 / 10 * 3, 1e-12);
  // No gate: every measurement is applied.
  KalmanFilter ungated(x, p);
  EXPECT_TRUE(ungated.UpdateLinear({1000, -1000}, 1.0));
}

TEST(KalmanTest, ExtendedFilterRecoversGroundVelocityThroughProjection) {
  HeightTiltCamera spec;
  const Camera camera = Camera::FromHeightTilt(spec);
  auto h = [&](const KalmanState& x, Eigen::Vector2d* z) { return camera.WorldToImage({x(0), x(2), 0}, z); };
  KalmanState x0;
  x0 << 0, 0, 10, 0;
  KalmanCovariance p = KalmanCovariance::Zero();
  p.diagonal() << 1, 4, 1, 4;
  KalmanFilter filter(x0, p);
  // Truth: walking at (1.2, 0.5) m/s from (-1, 9) m.
  for (int i = 1; i <= 80; ++i) {
    filter.Predict(0.1, 0.5);
    const double t = 0.1 * i;
    Eigen::Vector2d z;
    ASSERT_TRUE(camera.WorldToImage({-1 + 1.2 * t, 9 + 0.5 * t, 0}, &z));
    ASSERT_TRUE(filter.UpdateExtended(z, 0.5, h, 1e-4));
  }
  EXPECT_NEAR(filter.state()(1), 1.2, 0.012);
  EXPECT_NEAR(filter.state()(3), 0.5, 0.02);
}

}  // namespace
}  // namespace vidx
