// Colour appearance of the pedestrians (not in the thesis): an HSV histogram
// learnt while a pedestrian is alone, used to undo identity swaps after a
// group splits, to give a new identity to a pedestrian that no longer looks
// like itself, and to keep two people standing together apart (Refine).
#include "tracker/pedestrian_tracker.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "core/check.h"
#include "tracker/pedestrian_tracker_internal.h"

namespace vidx {
namespace {

// Bhattacharyya distance in [0, 1] between two normalised histograms.
double HistogramDistance(const cv::Mat& a, const cv::Mat& b) {
  return cv::compareHist(a, b, cv::HISTCMP_BHATTACHARYYA);
}

// Normalised HSV histogram of the foreground in `box`; empty when too little is seen.
cv::Mat BoxHistogram(const BoxPx& box, const cv::Mat& bgr, const cv::Mat& foreground) {
  const cv::Rect frame_rect(0, 0, bgr.cols, bgr.rows);
  const cv::Rect rect = cv::Rect(static_cast<int>(std::floor(box.x)), static_cast<int>(std::floor(box.y)),
                                 static_cast<int>(std::ceil(box.w)), static_cast<int>(std::ceil(box.h))) &
                        frame_rect;
  if (rect.area() < 16) return cv::Mat();
  const cv::Mat mask = foreground.empty() ? cv::Mat() : foreground(rect);
  if (!mask.empty() && cv::countNonZero(mask) < 16) return cv::Mat();
  cv::Mat hsv;
  cv::cvtColor(bgr(rect), hsv, cv::COLOR_BGR2HSV);
  // Hue x saturation x value: value keeps dark and light clothes of low
  // saturation (and gray video) apart.
  const int channels[] = {0, 1, 2};
  const int bins[] = {8, 4, 4};
  const float hue_range[] = {0, 180};
  const float unit_range[] = {0, 256};
  const float* ranges[] = {hue_range, unit_range, unit_range};
  cv::Mat histogram;
  cv::calcHist(&hsv, 1, channels, mask, histogram, 3, bins, ranges);
  const double total = cv::sum(histogram)[0];
  if (total <= 0) return cv::Mat();
  histogram /= total;
  return histogram;
}

}  // namespace

using pedestrian_internal::InsideFraction;

void PedestrianTracker::UpdateAppearance(const cv::Mat& bgr, const cv::Mat& foreground) {
  VIDX_CHECK(bgr.type() == CV_8UC3) << "appearance needs a BGR frame";
  VIDX_CHECK(foreground.empty() || (foreground.type() == CV_8UC1 && foreground.size() == bgr.size()))
      << "foreground mask must be CV_8UC1 of the frame's size";
  const size_t n = pedestrians_.size();
  auto learnt = [&](const Pedestrian& p) { return p.appearance_frames >= params_.appearance_min_frames; };
  // 1. Who is alone, and the frame's histogram of each pedestrian alone;
  //    the others note whom they are grouped with.
  std::vector<cv::Mat> histogram(n);
  std::vector<bool> alone(n, false);
  std::vector<bool> in_view(n, false);  // Alone with its box wholly in view: the identity rules apply.
  for (size_t i = 0; i < n; ++i) {
    Pedestrian& p = pedestrians_[i];
    if (p.blobs.empty() || p.box.Area() <= 0) continue;
    double covered_by_others = 0;
    for (size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      const double shared = IntersectionArea(p.box, pedestrians_[j].box);
      covered_by_others += shared;
      if (shared > 0 &&
          std::find(p.grouped_with.begin(), p.grouped_with.end(), pedestrians_[j].id) == p.grouped_with.end()) {
        p.grouped_with.push_back(pedestrians_[j].id);
      }
    }
    if (covered_by_others > params_.options.appearance.max_overlap * p.box.Area()) continue;
    alone[i] = true;
    histogram[i] = BoxHistogram(p.box, bgr, foreground);
    in_view[i] = !histogram[i].empty() && InsideFraction(p.box, image_size_) >= 0.999;
  }
  // 2. Pedestrians that were grouped and are apart again: swapped identities?
  for (size_t i = 0; i < n; ++i) {
    Pedestrian& p = pedestrians_[i];
    if (!alone[i]) continue;
    for (int64_t other : p.grouped_with) {
      size_t j = 0;
      while (j < n && pedestrians_[j].id != other) ++j;
      if (j == n || !alone[j] || !in_view[i] || !in_view[j]) continue;
      Pedestrian& q = pedestrians_[j];
      q.grouped_with.erase(std::remove(q.grouped_with.begin(), q.grouped_with.end(), p.id), q.grouped_with.end());
      if (!learnt(p) || !learnt(q)) continue;
      const double keep = HistogramDistance(p.appearance, histogram[i]) + HistogramDistance(q.appearance, histogram[j]);
      const double swap = HistogramDistance(p.appearance, histogram[j]) + HistogramDistance(q.appearance, histogram[i]);
      if (keep - swap <= params_.options.appearance.swap_margin) continue;
      std::swap(p.id, q.id);
      std::swap(p.appearance, q.appearance);
      std::swap(p.appearance_frames, q.appearance_frames);
      std::swap(p.age_frames, q.age_frames);
      std::swap(p.size_scale, q.size_scale);
      p.appearance_mismatch_frames = q.appearance_mismatch_frames = 0;
      counters_["identity_swaps"] += 1;
      break;  // At most one swap per pedestrian and cycle.
    }
    p.grouped_with.clear();
  }
  // 3. Learning, unless the pedestrian no longer looks like itself.
  for (size_t i = 0; i < n; ++i) {
    Pedestrian& p = pedestrians_[i];
    if (!alone[i] || histogram[i].empty()) continue;
    if (in_view[i] && learnt(p) &&
        HistogramDistance(p.appearance, histogram[i]) > params_.options.appearance.change_distance) {
      if (++p.appearance_mismatch_frames < params_.appearance_change_frames) continue;  // Not learnt meanwhile.
      p.id = next_id_++;
      p.age_frames = 0;
      p.appearance = cv::Mat();
      p.appearance_frames = 0;
      counters_["identity_changes"] += 1;
    }
    p.appearance_mismatch_frames = 0;
    if (p.appearance.empty()) {
      p.appearance = histogram[i];
    } else {
      // Running mean over the first cycles, then an exponential average.
      const double rate = std::max(params_.appearance_rate, 1.0 / (p.appearance_frames + 1));
      cv::addWeighted(p.appearance, 1.0 - rate, histogram[i], rate, 0.0, p.appearance);
    }
    ++p.appearance_frames;
  }
}

std::optional<double> PedestrianTracker::AppearanceDistance(const Pedestrian& a, const Pedestrian& b) const {
  if (a.appearance_frames < params_.appearance_min_frames || b.appearance_frames < params_.appearance_min_frames) {
    return std::nullopt;
  }
  return HistogramDistance(a.appearance, b.appearance);
}

}  // namespace vidx
