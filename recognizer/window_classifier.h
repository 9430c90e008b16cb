// The per-frame half of the track segmenter's window classification (thesis
// §4.4.3): a model's manifolds stacked so that each feature image is projected
// and compared with every reference point once.
//
// Incremental distances. Magnitude normalisation (§4.2.1) divides a window's
// feature images x_t by s = sqrt(sum_t |x_t|^2 / T), and a point is
// p_t = Phi^T x_t / s - Phi^T mu (4.8). With a_t = Phi^T x_t and c = Phi^T mu,
// the dot product of the unit point p_t/|p_t| with every unit reference point
// u_j is (u_j . a_t / s - u_j . c) / |p_t|, and
// |p_t|^2 = |a_t|^2 / s^2 - 2 a_t . c / s + |c|^2. So each frame is projected
// and compared with every reference point ONCE, in each orientation (mirrored
// or not) the first window that needs it asks for (O(mn + Nm) for N reference
// points); a window then costs O(TN) scalar operations
// whatever the length of the track, and its distances are exactly those of
// ActionRecognizer on the same window's features.
//
// Immutable after construction; may be shared by several threads.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "recognizer/action_model.h"
#include "recognizer/classifier.h"

namespace vidx {

// The model's manifolds, unit-normalised and stacked for per-frame dot
// products (MD and MAD use the reference manifolds, MDA the centroids; only
// the model's primary classifier is evaluated). Immutable.
class WindowClassifier {
 public:
  explicit WindowClassifier(const ActionModel& model);

  const ActionModel& model() const { return model_; }
  ClassifierKind kind() const { return kind_; }
  int num_points() const { return static_cast<int>(units_.cols()); }
  // The 10th percentile of the travel speeds of a label's training samples,
  // person heights per s (< 0: unknown; e.g. a version-1 model).
  double SlowSpeed(const std::string& label) const;
  // The 90th percentile of the same speeds (< 0: unknown).
  double FastSpeed(const std::string& label) const;

  // Per frame: the projections of one size-normalised, stacked feature image
  // x (not magnitude-normalised), unmirrored and mirrored.
  struct FrameProjection {
    Eigen::VectorXf dots[2];             // u_j . a for every reference point j; [0] unmirrored, [1] mirrored.
    double aa[2] = {0, 0};               // |a|^2.
    double ac[2] = {0, 0};               // a . c.
    bool projected[2] = {false, false};  // Whether orientation [o] has been computed.
    double xx = 0;                       // |x|^2.
    double energy = 0;                   // Mean value of x.
  };
  // Both orientations (the mirrored one when the model mirrors leftward travel).
  FrameProjection ProjectFrame(const Eigen::VectorXf& x) const;
  // Neither orientation yet: |x|^2 and the energy only.
  FrameProjection Measure(const Eigen::VectorXf& x) const;
  // Computes orientation o (0 unmirrored, 1 mirrored) of `p` from the same x, if not yet done.
  void Project(const Eigen::VectorXf& x, int orientation, FrameProjection* p) const;
  // The orientations a window needs: bit 0 unmirrored, bit 1 mirrored.
  int OrientationsFor(bool mirrored) const;

  // Ranked labels (nearest first, ties by label order) of the window made of
  // `frames`, mirrored when `mirrored` (labels marked directional always use
  // the unmirrored projections). The frames must have the orientations
  // OrientationsFor(mirrored).
  std::vector<RankedLabel> Rank(const std::vector<const FrameProjection*>& frames, bool mirrored) const;

 private:
  ActionModel model_;
  ClassifierKind kind_;
  Eigen::MatrixXf basis_[2];                  // Phi, and Phi with rows permuted so that Phi_m^T x = Phi^T mirror(x).
  Eigen::VectorXf c_;                         // Phi^T mu.
  double cc_ = 0;                             // |c|^2.
  Eigen::MatrixXf units_;                     // m x N unit points of every manifold, manifold after manifold.
  Eigen::VectorXf uc_;                        // u_j . c.
  std::vector<int> manifold_start_;           // First column of each manifold; one extra entry = N.
  std::vector<int> manifold_label_;           // Label index of each manifold.
  std::vector<bool> directional_;             // Per label.
  int mirrored_orientations_ = 0;             // OrientationsFor(true): 2, plus 1 if a label is directional.
  std::map<std::string, double> slow_speed_;  // Per label.
  std::map<std::string, double> fast_speed_;  // Per label.
};

}  // namespace vidx
