// Classifiers over reference manifolds, thesis §4.2.3.2, all with the
// distance (4.10):
//  - MD (minimum distance): the class of the nearest reference manifold;
//  - MAD (minimum average distance): the class with the smallest mean
//    distance to its reference manifolds;
//  - MDA (minimum distance to average, nearest centroid): the class whose
//    centroid manifold is nearest. The centroid of a class has as many points
//    as its reference manifolds have on average; its k-th point averages the
//    temporally nearest point of every reference manifold (no interpolation).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "core/status.h"
#include "recognizer/recognizer_options.h"

namespace vidx {

// ClassifierKind and CentroidMethod are options (recognizer/recognizer_options.h).
inline constexpr ClassifierKind kAllClassifiers[] = {ClassifierKind::kMinimumDistance,
                                                     ClassifierKind::kMinimumAverageDistance,
                                                     ClassifierKind::kMinimumDistanceToAverage};

// The manifold of one training sample (4.8).
struct ReferenceManifold {
  int label_index = 0;     // Index into the model's labels.
  std::string group;       // Performer or recording group.
  std::string source;      // Where the sample came from (file, clip name).
  Eigen::MatrixXf points;  // m x T.
  double speed_h_s = -1;   // The sample's horizontal travel speed, person heights per s; < 0 unknown.
};

// One class and its distance to the test manifold; lower is nearer.
struct RankedLabel {
  std::string label;
  double distance = 0;
};

// Centroid manifold of every label index in [0, num_labels) (MDA, §4.2.3.2).
// A label without references gets an empty (m x 0) centroid.
std::vector<Eigen::MatrixXf> ComputeCentroidManifolds(const std::vector<ReferenceManifold>& references, int num_labels,
                                                      CentroidMethod method = CentroidMethod::kTemporal);

// The mean of the k smallest of `distances` (all when k <= 0 or k exceeds
// their number), reordering them; MAD's distance to a label (§4.2.3.2).
double MeanOfNearest(std::vector<double>* distances, int k);

// Compares test manifolds to references. Holds unit-normalised copies of the
// reference and centroid manifolds so that every query is matrix products.
// Immutable after construction; Rank() may be called from several threads.
class ManifoldClassifier {
 public:
  // `dimensions` keeps the first that many rows (eigenvectors) of every
  // manifold; <= 0 keeps all. `directional[label]` marks labels whose
  // references are unmirrored (see DirectionOptions); empty = none. MAD
  // averages a label's `mad_nearest` nearest references (<= 0: all).
  ManifoldClassifier(const std::vector<std::string>& labels, const std::vector<ReferenceManifold>& references,
                     const std::vector<Eigen::MatrixXf>& centroids, int dimensions = 0,
                     const std::vector<bool>& directional = {}, int mad_nearest = 0);

  // Every label that has references, nearest first (ties by label order).
  // The test manifold needs at least `dimensions` rows and one column.
  // `unmirrored`, when given, is the test manifold before direction
  // mirroring and is compared with the directional labels' references.
  std::vector<RankedLabel> Rank(const Eigen::MatrixXf& test, ClassifierKind kind,
                                const Eigen::MatrixXf* unmirrored = nullptr) const;

  // The rankings of MD, MAD and MDA at once (each reference distance is
  // computed once), indexed like kAllClassifiers.
  std::vector<std::vector<RankedLabel>> RankAll(const Eigen::MatrixXf& test,
                                                const Eigen::MatrixXf* unmirrored = nullptr) const;

  int dimensions() const { return dimensions_; }

 private:
  std::vector<std::string> labels_;
  std::vector<std::vector<RankedLabel>> RankKinds(const Eigen::MatrixXf& test, const Eigen::MatrixXf* unmirrored,
                                                  bool references, bool centroids) const;

  std::vector<int> reference_labels_;
  std::vector<Eigen::MatrixXf> references_unit_;
  std::vector<Eigen::MatrixXf> centroids_unit_;
  std::vector<bool> directional_;
  int dimensions_ = 0;
  int mad_nearest_ = 0;
};

}  // namespace vidx
