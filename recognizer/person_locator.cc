#include "recognizer/person_locator.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "core/check.h"
#include "recognizer/eigenspace.h"

namespace vidx {
namespace {

cv::Mat ToGray(const cv::Mat& frame) {
  VIDX_CHECK(frame.type() == CV_8UC1 || frame.type() == CV_8UC3)
      << "frame must be CV_8UC1 or CV_8UC3, got type " << frame.type();
  if (frame.channels() == 1) return frame;
  cv::Mat gray;
  cv::cvtColor(frame, gray, cv::COLOR_BGR2GRAY);
  return gray;
}

}  // namespace

cv::Mat MedianBackground(const std::vector<cv::Mat>& frames, int max_frames) {
  VIDX_CHECK(!frames.empty()) << "no frames";
  const std::vector<int> picks =
      EvenlySpacedIndices(static_cast<int>(frames.size()), std::min<int>(max_frames, static_cast<int>(frames.size())));
  std::vector<cv::Mat> grays;
  for (int i : picks) grays.push_back(ToGray(frames[i]));
  const cv::Mat& first = grays.front();
  cv::Mat median(first.size(), CV_8UC1);
  std::vector<uint8_t> values(grays.size());
  for (int y = 0; y < first.rows; ++y) {
    for (int x = 0; x < first.cols; ++x) {
      for (size_t k = 0; k < grays.size(); ++k) values[k] = grays[k].at<uint8_t>(y, x);
      std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
      median.at<uint8_t>(y, x) = values[values.size() / 2];
    }
  }
  return median;
}

namespace {

// The bounding box of the largest foreground blob of `gray` against `scene`
// (at least min_area px), or an empty rectangle.
cv::Rect LargestBlob(const cv::Mat& gray, const cv::Mat& scene, const PersonLocatorOptions& options,
                     const cv::Mat& kernel, double min_area) {
  cv::Mat mask;
  cv::absdiff(gray, scene, mask);
  cv::threshold(mask, mask, options.foreground_threshold_gray, 255, cv::THRESH_BINARY);
  if (!kernel.empty()) {
    cv::morphologyEx(mask, mask, cv::MORPH_OPEN, kernel);
    cv::morphologyEx(mask, mask, cv::MORPH_CLOSE, kernel);
  }
  cv::Mat labels, stats, centroids;
  const int count = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8);
  int best = -1;
  for (int c = 1; c < count; ++c) {
    const int area = stats.at<int>(c, cv::CC_STAT_AREA);
    if (area < min_area) continue;
    if (best < 0 || area > stats.at<int>(best, cv::CC_STAT_AREA)) best = c;
  }
  if (best < 0) return cv::Rect();
  return cv::Rect(stats.at<int>(best, cv::CC_STAT_LEFT), stats.at<int>(best, cv::CC_STAT_TOP),
                  stats.at<int>(best, cv::CC_STAT_WIDTH), stats.at<int>(best, cv::CC_STAT_HEIGHT));
}

// Fills frames without a blob from the nearest earlier (else later) blob.
void FillMissingBlobs(const std::vector<bool>& found, std::vector<cv::Rect>* blobs) {
  std::vector<cv::Rect>& b = *blobs;
  int last = -1;
  for (size_t i = 0; i < b.size(); ++i) {
    if (found[i])
      last = static_cast<int>(i);
    else if (last >= 0)
      b[i] = b[last];
  }
  for (int i = static_cast<int>(b.size()) - 1, next = -1; i >= 0; --i) {
    if (found[i])
      next = i;
    else if (next >= 0 && !(b[i].area() > 0))
      b[i] = b[next];
  }
}

// Horizontal position by frame-to-frame correlation of the top third of the
// body (§4.3.2): the template cut at frame i-1 is searched along x in frame
// i within +-search_radius_h * h around the previous position, at the rows
// of the current blob's top.
std::vector<double> CorrelatedCentres(const std::vector<cv::Mat>& grays, const std::vector<cv::Rect>& blobs,
                                      const cv::Size& size, double h, const PersonLocatorOptions& options) {
  const int template_h = std::max(3, static_cast<int>(std::lround(options.template_height_fraction * h)));
  const int radius = std::max(1, static_cast<int>(std::lround(options.search_radius_h * h)));
  std::vector<double> center_x(grays.size());
  center_x[0] = blobs[0].x + 0.5 * blobs[0].width;
  for (size_t i = 1; i < grays.size(); ++i) {
    const cv::Rect previous = blobs[i - 1];
    const int tw = std::max(3, previous.width);
    const int tx = static_cast<int>(std::lround(center_x[i - 1] - 0.5 * tw));
    const cv::Rect tmpl_rect =
        cv::Rect(tx, previous.y, tw, std::min(template_h, previous.height)) & cv::Rect(0, 0, size.width, size.height);
    const double blob_center = blobs[i].x + 0.5 * blobs[i].width;
    center_x[i] = blob_center;
    if (tmpl_rect.width < 3 || tmpl_rect.height < 3) continue;
    const cv::Rect search = cv::Rect(tmpl_rect.x - radius, blobs[i].y, tmpl_rect.width + 2 * radius, tmpl_rect.height) &
                            cv::Rect(0, 0, size.width, size.height);
    if (search.width < tmpl_rect.width || search.height < tmpl_rect.height) continue;
    cv::Mat response;
    cv::matchTemplate(grays[i](search), grays[i - 1](tmpl_rect), response, cv::TM_CCOEFF_NORMED);
    cv::Point best;
    double best_score = 0;
    cv::minMaxLoc(response, nullptr, &best_score, nullptr, &best);
    const double shift = (search.x + best.x) - tmpl_rect.x;
    // Trust the correlation when it matches well, else the blob centre.
    if (best_score > options.min_correlation) center_x[i] = center_x[i - 1] + shift;
  }
  return center_x;
}

}  // namespace

LocatedPerson LocatePerson(const std::vector<cv::Mat>& frames, const PersonLocatorOptions& options,
                           const cv::Mat& background) {
  LocatedPerson result;
  if (frames.empty()) return result;
  const cv::Mat scene = background.empty() ? MedianBackground(frames) : ToGray(background);
  VIDX_CHECK(scene.size() == frames.front().size()) << "background size differs from the frames";
  const double min_area = options.min_blob_area_fraction * scene.total();
  const cv::Mat kernel = options.morphology_kernel_px > 0
                             ? cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(options.morphology_kernel_px,
                                                                                     options.morphology_kernel_px))
                             : cv::Mat();

  // Background subtraction: the largest foreground blob of every frame.
  std::vector<cv::Rect> blobs(frames.size());
  std::vector<bool> found(frames.size(), false);
  std::vector<cv::Mat> grays(frames.size());
  for (size_t i = 0; i < frames.size(); ++i) {
    grays[i] = ToGray(frames[i]);
    VIDX_CHECK(grays[i].size() == scene.size()) << "frame " << i << " has a different size";
    const cv::Rect blob = LargestBlob(grays[i], scene, options, kernel, min_area);
    if (blob.empty()) continue;
    blobs[i] = blob;
    found[i] = true;
    ++result.frames_with_blob;
    result.height_px = std::max<double>(result.height_px, blobs[i].height);
  }
  if (result.frames_with_blob == 0) return result;
  FillMissingBlobs(found, &blobs);
  const double h = result.height_px;
  const std::vector<double> center_x = CorrelatedCentres(grays, blobs, scene.size(), h, options);
  result.boxes.resize(frames.size());
  for (size_t i = 0; i < frames.size(); ++i) {
    BoxPx& box = result.boxes[i];
    box.h = h;
    box.w = std::max<double>(blobs[i].width, 1.0);
    box.x = center_x[i] - 0.5 * box.w;
    box.y = blobs[i].y + blobs[i].height - h;  // Bottom on the blob's base line.
  }
  return result;
}

std::vector<BoxPx> RefineMidLines(const std::vector<cv::Mat>& frames, const std::vector<BoxPx>& boxes, double height_px,
                                  const PersonLocatorOptions& options) {
  VIDX_CHECK(frames.size() == boxes.size()) << frames.size() << " frames, " << boxes.size() << " boxes";
  VIDX_CHECK(height_px > 0) << "person height must be > 0";
  const size_t n = frames.size();
  if (n < 2) return boxes;
  const int tw = std::max(3, static_cast<int>(std::lround(options.template_width_h * height_px)));
  const int th = std::max(3, static_cast<int>(std::lround(options.template_height_fraction * height_px)));
  const int radius = std::max(1, static_cast<int>(std::lround(options.search_radius_h * height_px)));
  // Cumulative displacement of the person from frame 0, by correlation.
  std::vector<double> position(n, 0.0);
  cv::Mat previous = ToGray(frames[0]);
  for (size_t i = 1; i < n; ++i) {
    const cv::Mat current = ToGray(frames[i]);
    const cv::Rect bounds(0, 0, current.cols, current.rows);
    const double box_shift = boxes[i].CenterX() - boxes[i - 1].CenterX();
    position[i] = position[i - 1] + box_shift;
    // Template: the top part of the person in frame i-1 around its mid line.
    const double mid_previous = boxes[0].CenterX() + position[i - 1];
    const int top_previous = static_cast<int>(std::lround(boxes[i - 1].Bottom() - height_px));
    const cv::Rect tmpl(static_cast<int>(std::lround(mid_previous - 0.5 * tw)), top_previous, tw, th);
    if ((tmpl & bounds) != tmpl) {
      previous = current;
      continue;
    }
    const int top_current = static_cast<int>(std::lround(boxes[i].Bottom() - height_px));
    const cv::Rect search = cv::Rect(tmpl.x - radius, top_current, tw + 2 * radius, th) & bounds;
    if (search.width < tw || search.height < th) {
      previous = current;
      continue;
    }
    cv::Mat response;
    cv::matchTemplate(current(search), previous(tmpl), response, cv::TM_CCOEFF_NORMED);
    cv::Point best;
    double score = 0;
    cv::minMaxLoc(response, nullptr, &score, nullptr, &best);
    if (score > options.min_correlation) {
      // Sub-pixel peak: the vertex of the parabola through the best score
      // and its two neighbours, so that frame-to-frame rounding does not add up.
      double peak = best.x;
      if (best.x > 0 && best.x + 1 < response.cols) {
        const double l = response.at<float>(best.y, best.x - 1);
        const double c = response.at<float>(best.y, best.x);
        const double r = response.at<float>(best.y, best.x + 1);
        const double curvature = l - 2 * c + r;
        if (curvature < 0) peak += 0.5 * (l - r) / curvature;
      }
      position[i] = position[i - 1] + (search.x + peak - tmpl.x);
    }
    previous = current;
  }
  // Anchor: the median offset between the boxes' centres and the positions.
  std::vector<double> offsets(n);
  for (size_t i = 0; i < n; ++i) offsets[i] = boxes[i].CenterX() - position[i];
  std::nth_element(offsets.begin(), offsets.begin() + n / 2, offsets.end());
  const double anchor = offsets[n / 2];
  std::vector<BoxPx> refined = boxes;
  for (size_t i = 0; i < n; ++i) refined[i].x = anchor + position[i] - 0.5 * boxes[i].w;
  return refined;
}

}  // namespace vidx
