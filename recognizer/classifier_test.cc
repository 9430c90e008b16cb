#include "recognizer/classifier.h"

#include <gtest/gtest.h>

namespace vidx {
namespace {

// Points on the unit circle at the given angles (degrees): a 2 x T manifold.
Eigen::MatrixXf Arc(std::initializer_list<float> degrees) {
  Eigen::MatrixXf m(2, static_cast<int>(degrees.size()));
  int c = 0;
  for (float d : degrees) {
    const float r = d * 3.14159265f / 180;
    m(0, c) = std::cos(r);
    m(1, c) = std::sin(r);
    ++c;
  }
  return m;
}

TEST(ClassifierTest, CentroidAveragesTemporallyNearestPoints) {
  std::vector<ReferenceManifold> references(2);
  references[0].label_index = 0;
  references[0].points = Eigen::MatrixXf(1, 3);
  references[0].points << 0, 3, 6;
  references[1].label_index = 0;
  references[1].points = Eigen::MatrixXf(1, 5);
  references[1].points << 10, 11, 12, 13, 14;
  // Mean length 4; relative times 0, 1/3, 2/3, 1 -> nearest indices
  // (0, 0), (1, 1), (1, 3), (2, 4) -> (0+10)/2, (3+11)/2, (3+13)/2, (6+14)/2.
  const auto centroids = ComputeCentroidManifolds(references, 2);
  ASSERT_EQ(centroids.size(), 2u);
  ASSERT_EQ(centroids[0].cols(), 4);
  EXPECT_FLOAT_EQ(centroids[0](0, 0), 5);
  EXPECT_FLOAT_EQ(centroids[0](0, 1), 7);
  EXPECT_FLOAT_EQ(centroids[0](0, 2), 8);
  EXPECT_FLOAT_EQ(centroids[0](0, 3), 10);
  EXPECT_EQ(centroids[1].cols(), 0);  // No references.
}

// Class "a" has arcs near 0 degrees, class "b" near 90 degrees, plus an
// outlier "b" manifold close to the test: MD picks the outlier's class, MAD
// and MDA the class that is nearer on average.
TEST(ClassifierTest, MdMadMdaRanking) {
  const std::vector<std::string> labels = {"a", "b"};
  std::vector<ReferenceManifold> references = {
      {0, "g1", "a1", Arc({0, 5, 10})}, {0, "g2", "a2", Arc({-5, 0, 5})},      {1, "g1", "b1", Arc({85, 90, 95})},
      {1, "g2", "b2", Arc({88, 92})},   {1, "g3", "b-outlier", Arc({19, 21})},
  };
  const auto centroids = ComputeCentroidManifolds(references, 2);
  const ManifoldClassifier classifier(labels, references, centroids);
  const Eigen::MatrixXf test = Arc({18, 20, 22});
  const auto md = classifier.Rank(test, ClassifierKind::kMinimumDistance);
  const auto mad = classifier.Rank(test, ClassifierKind::kMinimumAverageDistance);
  const auto mda = classifier.Rank(test, ClassifierKind::kMinimumDistanceToAverage);
  ASSERT_EQ(md.size(), 2u);
  EXPECT_EQ(md[0].label, "b");
  EXPECT_EQ(mad[0].label, "a");
  EXPECT_EQ(mda[0].label, "a");
  EXPECT_LT(mad[0].distance, mad[1].distance);
  // MD distance of "b" is the distance to the outlier: 2 chords of 1 and 1 degree
  // one way (18->19, 22->21, 20->19/21), and back: mean chord lengths.
  const double chord1 = 2 * std::sin(0.5 * 3.14159265 / 180);
  EXPECT_NEAR(md[0].distance, chord1 + chord1, 1e-4);
}

// MAD over a label's k nearest references: k = 1 is MD, k >= the number of
// references (or 0) the thesis's MAD; in between, "b"'s outlier and nearest
// regular arc.
TEST(ClassifierTest, MadOfTheNearestReferences) {
  const std::vector<std::string> labels = {"a", "b"};
  const std::vector<ReferenceManifold> references = {
      {0, "g1", "a1", Arc({0, 5, 10})}, {0, "g2", "a2", Arc({-5, 0, 5})},      {1, "g1", "b1", Arc({85, 90, 95})},
      {1, "g2", "b2", Arc({88, 92})},   {1, "g3", "b-outlier", Arc({19, 21})},
  };
  const auto centroids = ComputeCentroidManifolds(references, 2);
  const Eigen::MatrixXf test = Arc({18, 20, 22});
  const ManifoldClassifier all(labels, references, centroids);
  auto distance_of = [](const std::vector<RankedLabel>& ranked, const std::string& label) {
    for (const RankedLabel& r : ranked) {
      if (r.label == label) return r.distance;
    }
    return -1.0;
  };
  const auto md = all.Rank(test, ClassifierKind::kMinimumDistance);
  const auto mad = all.Rank(test, ClassifierKind::kMinimumAverageDistance);
  for (int k : {1, 2, 3, 10}) {
    const ManifoldClassifier nearest(labels, references, centroids, 0, {}, k);
    const auto ranked = nearest.Rank(test, ClassifierKind::kMinimumAverageDistance);
    if (k == 1) {
      EXPECT_NEAR(distance_of(ranked, "b"), distance_of(md, "b"), 1e-12);
      EXPECT_EQ(ranked[0].label, "b");  // The outlier wins, as with MD.
    } else if (k >= 3) {
      EXPECT_NEAR(distance_of(ranked, "b"), distance_of(mad, "b"), 1e-12) << k;
    }
    EXPECT_NEAR(distance_of(ranked, "a"), k == 1 ? distance_of(md, "a") : distance_of(mad, "a"), 1e-12) << k;
  }
  std::vector<double> d = {4, 1, 3, 2};
  EXPECT_DOUBLE_EQ(MeanOfNearest(&d, 2), 1.5);
  EXPECT_DOUBLE_EQ(MeanOfNearest(&d, 0), 2.5);
  EXPECT_DOUBLE_EQ(MeanOfNearest(&d, 9), 2.5);
}

TEST(ClassifierTest, ParsesNames) {
  EXPECT_EQ(*ParseEnum<ClassifierKind>("mad", "classifier.method"), ClassifierKind::kMinimumAverageDistance);
  EXPECT_STREQ(NameOf(ClassifierKind::kMinimumDistanceToAverage), "mda");
  const StatusOr<ClassifierKind> bad = ParseEnum<ClassifierKind>("knn", "classifier.method");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().message(), "classifier.method must be md, mad or mda, got 'knn'");
}

}  // namespace
}  // namespace vidx
