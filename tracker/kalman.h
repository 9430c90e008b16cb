// Kalman filters of the pedestrian model, thesis §3.3.1-§3.3.2.4.
//
// State x = [x, x', y, y']^T (position and velocity along two axes), constant
// velocity dynamics x_{t+1} = F x_t + v_t (3.4) with
//   F = [1 dt 0 0; 0 1 0 0; 0 0 1 dt; 0 0 0 1],
//   Q = [A 0; 0 A] q,  A = [dt^3/3 dt^2/2; dt^2/2 dt],  q = acceleration variance.
// Measurements z = [u v]^T (image px) with R = sigma^2 I.
//  - LinearKalman: h(x) = H x, H = [1 0 0 0; 0 0 1 0] (3.8), update (3.9); the
//    2-D dynamics models (state in image px).
//  - Extended Kalman update (3.10) for the 3-D dynamics model: the state is on
//    the ground (m) and h projects it into the image; H is h's Jacobian.
// Units are whatever the caller's state uses (px or m, and per second).
#pragma once

#include <functional>

#include <Eigen/Core>

namespace vidx {

using KalmanState = Eigen::Vector4d;
using KalmanCovariance = Eigen::Matrix4d;

// F of (3.4) for the interval dt_s.
Eigen::Matrix4d TransitionMatrix(double dt_s);
// Q of §3.3.1 for the interval dt_s and acceleration variance q.
Eigen::Matrix4d ProcessNoise(double dt_s, double q);

class KalmanFilter {
 public:
  KalmanFilter(const KalmanState& x, const KalmanCovariance& p) : x_(x), p_(p) {}

  // Prediction (3.6): x = F x, P = F P F^T + Q.
  void Predict(double dt_s, double q);
  // Validation gate (not in the thesis): with gate_sq > 0, a measurement
  // whose squared Mahalanobis distance to the prediction,
  // (z - h(x))^T S^-1 (z - h(x)) with S = H P H^T + R, exceeds gate_sq is
  // not applied (the updates return false); 0 = every measurement is applied.
  // The distance of the last measurement offered is kept either way.
  //
  // Linear update (3.9) with z = H x + w. False if gated out.
  bool UpdateLinear(const Eigen::Vector2d& z, double sigma, double gate_sq = 0);
  // Extended update (3.10): z = h(x) + w; h's Jacobian is taken numerically
  // with step `jacobian_step` in state units. Returns false (no update) if h
  // fails at the prediction or the measurement is gated out.
  bool UpdateExtended(const Eigen::Vector2d& z, double sigma,
                      const std::function<bool(const KalmanState&, Eigen::Vector2d*)>& h, double jacobian_step,
                      double gate_sq = 0);
  // Squared Mahalanobis distance of the last measurement offered (0 before
  // any, and after an extended update whose h failed).
  double last_innovation_sq() const { return last_innovation_sq_; }

  const KalmanState& state() const { return x_; }
  const KalmanCovariance& covariance() const { return p_; }
  void set_state(const KalmanState& x) { x_ = x; }

 private:
  bool Correct(const Eigen::Matrix<double, 2, 4>& h, const Eigen::Vector2d& innovation, double sigma, double gate_sq);

  KalmanState x_;
  KalmanCovariance p_;
  double last_innovation_sq_ = 0;
};

}  // namespace vidx
