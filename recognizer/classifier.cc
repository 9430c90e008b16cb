#include "recognizer/classifier.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "core/check.h"
#include "recognizer/manifold_distance.h"

namespace vidx {

namespace {

// kAligned: medoid template; each template point averages the nearest
// (unit-normalised) point of every member.
Eigen::MatrixXf AlignedCentroid(const std::vector<const Eigen::MatrixXf*>& members) {
  std::vector<Eigen::MatrixXf> unit;
  for (const Eigen::MatrixXf* points : members) unit.push_back(NormalizeColumns(*points));
  size_t medoid = 0;
  if (members.size() > 2) {
    std::vector<double> total(members.size(), 0.0);
    for (size_t a = 0; a < members.size(); ++a) {
      for (size_t b = a + 1; b < members.size(); ++b) {
        const double d = ManifoldDistanceNormalized(unit[a], unit[b]);
        total[a] += d;
        total[b] += d;
      }
    }
    medoid = static_cast<size_t>(std::min_element(total.begin(), total.end()) - total.begin());
  }
  const Eigen::MatrixXf& tmpl = unit[medoid];
  Eigen::MatrixXf centroid = Eigen::MatrixXf::Zero(tmpl.rows(), tmpl.cols());
  for (const Eigen::MatrixXf& member : unit) {
    // Nearest member point of each template point: the largest dot product
    // between unit vectors.
    const Eigen::MatrixXf dot = tmpl.transpose() * member;
    for (Eigen::Index k = 0; k < tmpl.cols(); ++k) {
      Eigen::Index nearest = 0;
      dot.row(k).maxCoeff(&nearest);
      centroid.col(k) += member.col(nearest);
    }
  }
  return centroid / static_cast<float>(members.size());
}

}  // namespace

std::vector<Eigen::MatrixXf> ComputeCentroidManifolds(const std::vector<ReferenceManifold>& references, int num_labels,
                                                      CentroidMethod method) {
  const Eigen::Index m = references.empty() ? 0 : references.front().points.rows();
  std::vector<std::vector<const Eigen::MatrixXf*>> members(num_labels);
  for (const ReferenceManifold& reference : references) {
    VIDX_CHECK(reference.label_index >= 0 && reference.label_index < num_labels)
        << "label index " << reference.label_index << " of " << num_labels;
    VIDX_CHECK(reference.points.rows() == m && reference.points.cols() > 0)
        << "reference manifold " << reference.source << " is " << reference.points.rows() << "x"
        << reference.points.cols();
    members[reference.label_index].push_back(&reference.points);
  }
  std::vector<Eigen::MatrixXf> centroids(num_labels, Eigen::MatrixXf(m, 0));
  for (int label = 0; label < num_labels; ++label) {
    const auto& class_members = members[label];
    if (class_members.empty()) continue;
    if (method == CentroidMethod::kAligned) {
      centroids[label] = AlignedCentroid(class_members);
      continue;
    }
    // As many points as the class's manifolds have on average (§4.2.3.2).
    double mean_length = 0;
    for (const Eigen::MatrixXf* points : class_members) mean_length += points->cols();
    mean_length /= static_cast<double>(class_members.size());
    const int length = std::max(1, static_cast<int>(std::lround(mean_length)));
    Eigen::MatrixXf centroid = Eigen::MatrixXf::Zero(m, length);
    for (int k = 0; k < length; ++k) {
      // Relative time of centroid point k, and the temporally nearest point
      // j = round(tau (T - 1)) of each reference manifold; no interpolation.
      const double tau = length == 1 ? 0.5 : static_cast<double>(k) / (length - 1);
      for (const Eigen::MatrixXf* points : class_members) {
        const Eigen::Index j = std::lround(tau * static_cast<double>(points->cols() - 1));
        centroid.col(k) += points->col(j);
      }
    }
    centroid /= static_cast<float>(class_members.size());
    centroids[label] = std::move(centroid);
  }
  return centroids;
}

ManifoldClassifier::ManifoldClassifier(const std::vector<std::string>& labels,
                                       const std::vector<ReferenceManifold>& references,
                                       const std::vector<Eigen::MatrixXf>& centroids, int dimensions,
                                       const std::vector<bool>& directional, int mad_nearest)
    : labels_(labels), directional_(directional), mad_nearest_(mad_nearest) {
  if (directional_.empty()) directional_.assign(labels.size(), false);
  VIDX_CHECK(directional_.size() == labels.size())
      << directional_.size() << " directional flags for " << labels.size() << " labels";
  VIDX_CHECK(!references.empty()) << "no reference manifolds";
  VIDX_CHECK(centroids.size() == labels.size()) << centroids.size() << " centroids for " << labels.size() << " labels";
  const int m = static_cast<int>(references.front().points.rows());
  dimensions_ = dimensions <= 0 ? m : std::min(dimensions, m);
  for (const ReferenceManifold& reference : references) {
    VIDX_CHECK(reference.label_index >= 0 && reference.label_index < static_cast<int>(labels.size()))
        << "label index " << reference.label_index;
    reference_labels_.push_back(reference.label_index);
    references_unit_.push_back(NormalizeColumns(reference.points.topRows(dimensions_)));
  }
  for (const Eigen::MatrixXf& centroid : centroids) {
    centroids_unit_.push_back(centroid.cols() == 0 ? Eigen::MatrixXf(dimensions_, 0)
                                                   : NormalizeColumns(centroid.topRows(dimensions_)));
  }
}

double MeanOfNearest(std::vector<double>* distances, int k) {
  VIDX_CHECK(!distances->empty()) << "no distances";
  const int n = static_cast<int>(distances->size());
  const int count = k > 0 ? std::min(k, n) : n;
  if (count < n) std::nth_element(distances->begin(), distances->begin() + (count - 1), distances->end());
  double sum = 0;
  for (int i = 0; i < count; ++i) sum += (*distances)[i];
  return sum / count;
}

std::vector<RankedLabel> ManifoldClassifier::Rank(const Eigen::MatrixXf& test, ClassifierKind kind,
                                                  const Eigen::MatrixXf* unmirrored) const {
  const bool centroid = kind == ClassifierKind::kMinimumDistanceToAverage;
  std::vector<std::vector<RankedLabel>> all = RankKinds(test, unmirrored, !centroid, centroid);
  return std::move(all[static_cast<int>(kind)]);
}

std::vector<std::vector<RankedLabel>> ManifoldClassifier::RankAll(const Eigen::MatrixXf& test,
                                                                  const Eigen::MatrixXf* unmirrored) const {
  return RankKinds(test, unmirrored, true, true);
}

std::vector<std::vector<RankedLabel>> ManifoldClassifier::RankKinds(const Eigen::MatrixXf& test,
                                                                    const Eigen::MatrixXf* unmirrored, bool references,
                                                                    bool centroids) const {
  VIDX_CHECK(test.rows() >= dimensions_ && test.cols() > 0)
      << "test manifold is " << test.rows() << "x" << test.cols() << ", need " << dimensions_ << " rows";
  const Eigen::MatrixXf canonical_unit = NormalizeColumns(test.topRows(dimensions_));
  Eigen::MatrixXf unmirrored_unit;
  if (unmirrored != nullptr) {
    VIDX_CHECK(unmirrored->rows() == test.rows() && unmirrored->cols() == test.cols())
        << "unmirrored test manifold differs in size";
    unmirrored_unit = NormalizeColumns(unmirrored->topRows(dimensions_));
  }
  // Directional labels are compared with the unmirrored test manifold.
  auto test_for = [&](int label) -> const Eigen::MatrixXf& {
    return directional_[label] && unmirrored != nullptr ? unmirrored_unit : canonical_unit;
  };
  const size_t num_labels = labels_.size();
  const double inf = std::numeric_limits<double>::infinity();
  // distance[kind][label], kinds in kAllClassifiers order: MD, MAD, MDA.
  std::vector<std::vector<double>> distance(3, std::vector<double>(num_labels, inf));
  if (centroids) {
    for (size_t label = 0; label < num_labels; ++label) {
      if (centroids_unit_[label].cols() == 0) continue;
      distance[2][label] = ManifoldDistanceNormalized(test_for(static_cast<int>(label)), centroids_unit_[label]);
    }
  }
  if (references) {
    std::vector<std::vector<double>> per_label(num_labels);
    for (size_t r = 0; r < references_unit_.size(); ++r) {
      const int label = reference_labels_[r];
      const double d = ManifoldDistanceNormalized(test_for(label), references_unit_[r]);
      distance[0][label] = std::min(distance[0][label], d);  // MD: nearest reference.
      per_label[label].push_back(d);
    }
    for (size_t label = 0; label < num_labels; ++label) {
      if (!per_label[label].empty()) distance[1][label] = MeanOfNearest(&per_label[label], mad_nearest_);  // MAD.
    }
  }
  std::vector<std::vector<RankedLabel>> ranked(3);
  for (int kind = 0; kind < 3; ++kind) {
    std::vector<size_t> order(num_labels);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t a, size_t b) { return distance[kind][a] < distance[kind][b]; });
    for (size_t label : order) {
      if (distance[kind][label] == inf) continue;
      ranked[kind].push_back({labels_[label], distance[kind][label]});
    }
  }
  return ranked;
}

}  // namespace vidx
