#include "tracker/kalman.h"

#include <Eigen/Dense>

namespace vidx {

Eigen::Matrix4d TransitionMatrix(double dt_s) {
  Eigen::Matrix4d f = Eigen::Matrix4d::Identity();
  f(0, 1) = dt_s;
  f(2, 3) = dt_s;
  return f;
}

Eigen::Matrix4d ProcessNoise(double dt_s, double q) {
  // §3.3.1 (after Bar-Shalom [3] p. 84): Q = [A 0; 0 A] q, A = [dt^3/3 dt^2/2; dt^2/2 dt].
  Eigen::Matrix2d a;
  a << dt_s * dt_s * dt_s / 3, dt_s * dt_s / 2, dt_s * dt_s / 2, dt_s;
  Eigen::Matrix4d out = Eigen::Matrix4d::Zero();
  out.block<2, 2>(0, 0) = a * q;
  out.block<2, 2>(2, 2) = a * q;
  return out;
}

void KalmanFilter::Predict(double dt_s, double q) {
  // (3.6): x^ = F x, P^ = F P F^T + Q.
  const Eigen::Matrix4d f = TransitionMatrix(dt_s);
  x_ = f * x_;
  p_ = f * p_ * f.transpose() + ProcessNoise(dt_s, q);
}

bool KalmanFilter::Correct(const Eigen::Matrix<double, 2, 4>& h, const Eigen::Vector2d& innovation, double sigma,
                           double gate_sq) {
  // K = P^ H^T (H P^ H^T + R)^-1;  x = x^ + K (z - h(x^));  P = (I - K H) P^.
  const Eigen::Matrix2d r = Eigen::Matrix2d::Identity() * sigma * sigma;
  const Eigen::Matrix2d s = h * p_ * h.transpose() + r;
  const Eigen::Matrix2d s_inverse = s.inverse();
  last_innovation_sq_ = innovation.dot(s_inverse * innovation);
  if (gate_sq > 0 && last_innovation_sq_ > gate_sq) return false;
  const Eigen::Matrix<double, 4, 2> k = p_ * h.transpose() * s_inverse;
  x_ = x_ + k * innovation;
  p_ = (Eigen::Matrix4d::Identity() - k * h) * p_;
  return true;
}

bool KalmanFilter::UpdateLinear(const Eigen::Vector2d& z, double sigma, double gate_sq) {
  // (3.8): H = [1 0 0 0; 0 0 1 0].
  Eigen::Matrix<double, 2, 4> h = Eigen::Matrix<double, 2, 4>::Zero();
  h(0, 0) = 1;
  h(1, 2) = 1;
  return Correct(h, z - h * x_, sigma, gate_sq);
}

bool KalmanFilter::UpdateExtended(const Eigen::Vector2d& z, double sigma,
                                  const std::function<bool(const KalmanState&, Eigen::Vector2d*)>& h,
                                  double jacobian_step, double gate_sq) {
  Eigen::Vector2d predicted;
  last_innovation_sq_ = 0;  // Unknown if h fails.
  if (!h(x_, &predicted)) return false;
  // H = dh/dx at the prediction, by central differences.
  Eigen::Matrix<double, 2, 4> jacobian;
  for (int i = 0; i < 4; ++i) {
    KalmanState plus = x_, minus = x_;
    plus(i) += jacobian_step;
    minus(i) -= jacobian_step;
    Eigen::Vector2d hp, hm;
    if (!h(plus, &hp) || !h(minus, &hm)) return false;  // last_innovation_sq_ stays 0.
    jacobian.col(i) = (hp - hm) / (2 * jacobian_step);
  }
  return Correct(jacobian, z - predicted, sigma, gate_sq);
}

}  // namespace vidx
