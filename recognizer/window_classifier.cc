#include "recognizer/window_classifier.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/check.h"
#include "recognizer/manifold_distance.h"
#include "recognizer/normalization.h"
#include "recognizer/recognizer.h"

namespace vidx {

namespace {

ClassifierKind KindOf(const ActionModel& model) { return model.options.classifier.method; }

}  // namespace

WindowClassifier::WindowClassifier(const ActionModel& model) : model_(model), kind_(KindOf(model)) {
  const NormalizationOptions& norm = model_.options.normalization;
  basis_[0] = model_.eigenspace.basis;
  // mirror(x) = P x for a symmetric permutation P, so Phi^T P x = (P Phi)^T x.
  basis_[1] = MirrorStacked(basis_[0], norm.width_px, norm.height_px);
  c_ = basis_[0].transpose() * model_.eigenspace.mean;
  cc_ = c_.squaredNorm();
  directional_ = DirectionalLabelFlags(model_);

  std::vector<Eigen::MatrixXf> manifolds;
  if (kind_ == ClassifierKind::kMinimumDistanceToAverage) {
    for (size_t label = 0; label < model_.centroids.size(); ++label) {
      if (model_.centroids[label].cols() == 0) continue;
      manifolds.push_back(NormalizeColumns(model_.centroids[label]));
      manifold_label_.push_back(static_cast<int>(label));
    }
  } else {
    for (const ReferenceManifold& reference : model_.references) {
      manifolds.push_back(NormalizeColumns(reference.points));
      manifold_label_.push_back(reference.label_index);
    }
  }
  VIDX_CHECK(!manifolds.empty()) << "model without manifolds";
  int total = 0;
  for (const Eigen::MatrixXf& m : manifolds) {
    manifold_start_.push_back(total);
    total += static_cast<int>(m.cols());
  }
  manifold_start_.push_back(total);
  units_.resize(basis_[0].cols(), total);
  for (size_t k = 0; k < manifolds.size(); ++k) {
    units_.middleCols(manifold_start_[k], manifolds[k].cols()) = manifolds[k];
  }
  uc_ = units_.transpose() * c_;
  for (int label : manifold_label_) mirrored_orientations_ |= directional_[label] ? 1 : 2;

  std::vector<std::vector<double>> speeds(model_.labels.size());
  for (const ReferenceManifold& reference : model_.references) {
    if (reference.speed_h_s >= 0) speeds[reference.label_index].push_back(reference.speed_h_s);
  }
  for (size_t label = 0; label < speeds.size(); ++label) {
    std::vector<double>& v = speeds[label];
    if (v.empty()) continue;
    const size_t k = v.size() / 10;
    std::nth_element(v.begin(), v.begin() + k, v.end());
    slow_speed_[model_.labels[label]] = v[k];
    const size_t k9 = v.size() - 1 - v.size() / 10;
    std::nth_element(v.begin(), v.begin() + k9, v.end());
    fast_speed_[model_.labels[label]] = v[k9];
  }
}

double WindowClassifier::SlowSpeed(const std::string& label) const {
  auto it = slow_speed_.find(label);
  return it == slow_speed_.end() ? -1.0 : it->second;
}

double WindowClassifier::FastSpeed(const std::string& label) const {
  auto it = fast_speed_.find(label);
  return it == fast_speed_.end() ? -1.0 : it->second;
}

WindowClassifier::FrameProjection WindowClassifier::Measure(const Eigen::VectorXf& x) const {
  VIDX_CHECK(x.size() == basis_[0].rows()) << "feature image has " << x.size() << " values, model " << basis_[0].rows();
  FrameProjection p;
  p.xx = x.squaredNorm();
  // Energy of the motion channel (the first plane; the only one without flow).
  p.energy = x.head(model_.options.normalization.PixelCount()).mean();
  return p;
}

void WindowClassifier::Project(const Eigen::VectorXf& x, int o, FrameProjection* p) const {
  VIDX_CHECK(o == 0 || (o == 1 && model_.options.direction.mirror_leftward)) << "orientation " << o;
  if (p->projected[o]) return;
  const Eigen::VectorXf a = basis_[o].transpose() * x;  // Phi^T x, before mean removal (4.8).
  p->dots[o] = units_.transpose() * a;
  p->aa[o] = a.squaredNorm();
  p->ac[o] = a.dot(c_);
  p->projected[o] = true;
}

WindowClassifier::FrameProjection WindowClassifier::ProjectFrame(const Eigen::VectorXf& x) const {
  FrameProjection p = Measure(x);
  Project(x, 0, &p);
  if (model_.options.direction.mirror_leftward) Project(x, 1, &p);
  return p;
}

int WindowClassifier::OrientationsFor(bool mirrored) const { return mirrored ? mirrored_orientations_ : 1; }

std::vector<RankedLabel> WindowClassifier::Rank(const std::vector<const FrameProjection*>& frames,
                                                bool mirrored) const {
  VIDX_CHECK(!frames.empty()) << "empty window";
  const double T = static_cast<double>(frames.size());
  // Magnitude normalisation (§4.2.1): x / s with s = |X| / sqrt(T).
  double inv_s = 1;
  if (model_.options.normalization.magnitude) {
    double xx = 0;
    for (const FrameProjection* f : frames) xx += f->xx;
    const double s = std::sqrt(xx / T);
    inv_s = s > 0 ? 1.0 / s : 0.0;  // An all-zero window stays zero.
  }
  const int num_manifolds = static_cast<int>(manifold_label_.size());
  const int N = num_points();
  // |p_t/|p_t| - u_j| = sqrt(2 - 2 cos_tj) falls as cos_tj rises, so the
  // nearest points are found on the cosines and only the minima are rooted.
  std::vector<double> row_sum(num_manifolds, 0.0);  // sum_t min_j |p_t - u_j| per manifold.
  Eigen::ArrayXf column_max = Eigen::ArrayXf::Constant(N, -std::numeric_limits<float>::infinity());
  Eigen::ArrayXf cosines[2];
  auto distance_of = [](float cosine) { return std::sqrt(std::max(0.0f, 2.0f - 2.0f * cosine)); };
  const int needed = OrientationsFor(mirrored);
  for (const FrameProjection* f : frames) {
    for (int o = 0; o < 2; ++o) {
      if (!(needed & (1 << o))) continue;
      VIDX_CHECK(f->projected[o]) << "frame not projected in orientation " << o;
      const double norm2 = f->aa[o] * inv_s * inv_s - 2 * f->ac[o] * inv_s + cc_;
      const double norm = std::sqrt(std::max(0.0, norm2));
      if (norm > 1e-12) {
        cosines[o] = (f->dots[o].array() * static_cast<float>(inv_s) - uc_.array()) * static_cast<float>(1.0 / norm);
      } else {
        cosines[o] = Eigen::ArrayXf::Constant(N, 0.5f);  // A zero point is at distance 1 from any unit point.
      }
    }
    for (int k = 0; k < num_manifolds; ++k) {
      const int o = mirrored && !directional_[manifold_label_[k]] ? 1 : 0;
      const int start = manifold_start_[k], size = manifold_start_[k + 1] - start;
      const auto segment = cosines[o].segment(start, size);
      row_sum[k] += distance_of(segment.maxCoeff());
      column_max.segment(start, size) = column_max.segment(start, size).max(segment);
    }
  }
  // (4.10): D = d(test, ref) + d(ref, test).
  std::vector<double> distance(num_manifolds);
  for (int k = 0; k < num_manifolds; ++k) {
    double back = 0;
    for (int j = manifold_start_[k]; j < manifold_start_[k + 1]; ++j) back += distance_of(column_max[j]);
    distance[k] = row_sum[k] / T + back / (manifold_start_[k + 1] - manifold_start_[k]);
  }
  // Per label: MD the nearest manifold, MAD the mean, MDA the centroid's (§4.2.3.2).
  const size_t num_labels = model_.labels.size();
  const bool average = kind_ == ClassifierKind::kMinimumAverageDistance;
  std::vector<double> best(num_labels, std::numeric_limits<double>::infinity());
  std::vector<std::vector<double>> per_label(average ? num_labels : 0);
  for (int k = 0; k < num_manifolds; ++k) {
    const int label = manifold_label_[k];
    best[label] = std::min(best[label], distance[k]);
    if (average) per_label[label].push_back(distance[k]);
  }
  std::vector<RankedLabel> ranked;
  for (size_t label = 0; label < num_labels; ++label) {
    if (best[label] == std::numeric_limits<double>::infinity()) continue;  // No manifold of this label.
    const double d = average ? MeanOfNearest(&per_label[label], model_.options.classifier.mad_nearest) : best[label];
    ranked.push_back(RankedLabel{model_.labels[label], d});
  }
  std::stable_sort(ranked.begin(), ranked.end(),
                   [](const RankedLabel& a, const RankedLabel& b) { return a.distance < b.distance; });
  return ranked;
}

}  // namespace vidx
