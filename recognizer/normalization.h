// Magnitude and size normalisation of an action's feature images, thesis
// §4.2.1, and the direction-of-travel normalisation (mirroring).
#pragma once

#include <vector>

#include <Eigen/Dense>
#include <opencv2/core.hpp>

#include "core/types.h"
#include "recognizer/recognizer_options.h"

namespace vidx {

// The size feature images are normalised to: width_px x height_px.
inline cv::Size NormalizedSize(const NormalizationOptions& options) {
  return cv::Size(options.width_px, options.height_px);
}

// Size normalisation: resizes a CV_32F feature image (any channel count) to
// width_px x height_px (area averaging when shrinking, itself a low-pass).
// An image of that size already is returned as it is (not copied).
cv::Mat ResizeFeatureImage(const cv::Mat& feature, int width_px, int height_px);

// Stacks the columns of a CV_32F image into one vector of rows*cols*channels
// values (column after column, §4.2.2.2; channel after channel).
Eigen::VectorXf StackColumns(const cv::Mat& image);
// The inverse of StackColumns for display: a rows x cols CV_32FC1 image.
cv::Mat UnstackColumns(const Eigen::VectorXf& vector, int rows, int cols);

// Magnitude normalisation (§4.2.1): the columns of `images` (one feature
// image each) are divided by the 2-norm of all their values together and
// multiplied by sqrt(number of columns). An all-zero action stays zero.
void NormalizeMagnitude(Eigen::MatrixXf* images);

// Direction of travel from the person's boxes: +1 right, -1 left, 0 in place
// (net travel of the box centre, from a least-squares line through the
// centres, below min_travel_h person heights). `height_px` is the person's
// height (> 0).
int TravelDirection(const std::vector<BoxPx>& boxes, double height_px, const DirectionOptions& options);

// Signed net horizontal travel of the box centre over the boxes, person
// heights (+ = right): the least-squares slope times (n - 1). 0 for < 2 boxes.
double NetTravelH(const std::vector<BoxPx>& boxes, double height_px);
// TravelDirection of a net travel from NetTravelH.
int TravelDirectionOf(double travel_h, const DirectionOptions& options);

// Horizontal travel speed of the box centre, person heights per frame (the
// magnitude of the least-squares slope of TravelDirection). 0 for < 2 boxes.
double TravelSpeedPerFrame(const std::vector<BoxPx>& boxes, double height_px);

// The channel a feature-image channel becomes when the image is mirrored: the
// +x and -x flow channels of a kFlowFeatureChannels image swap; others stay.
int MirroredChannel(int channel, int channels);

// Mirrors a feature image horizontally (flow channels swapped as above).
cv::Mat MirrorFeatureImage(const cv::Mat& image);

// Mirrors stacked feature images (columns of `images`, each a width x height
// image of one or more channels, stacked as StackColumns does) horizontally.
Eigen::MatrixXf MirrorStacked(const Eigen::MatrixXf& images, int width_px, int height_px);

// Size-normalises every feature image, mirrors them horizontally when
// `mirror` is set, stacks them as the columns of an n x T matrix
// (n = width_px * height_px) and applies magnitude normalisation if enabled.
Eigen::MatrixXf NormalizeAction(const std::vector<cv::Mat>& features, bool mirror, const NormalizationOptions& options);

}  // namespace vidx
