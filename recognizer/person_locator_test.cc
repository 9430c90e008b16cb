#include "recognizer/person_locator.h"

#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

namespace vidx {
namespace {

// A textured figure (a head and a body, 50 px tall) walking right at 3 px a
// frame over a noisy background; its bottom bobs by up to 2 px.
std::vector<cv::Mat> WalkingFigure(std::vector<double>* true_center_x) {
  std::mt19937 rng(3);
  std::normal_distribution<float> noise(0, 3);
  cv::Mat background(120, 200, CV_8UC1);
  cv::randu(background, 90, 110);
  std::vector<cv::Mat> frames;
  for (int i = 0; i < 30; ++i) {
    cv::Mat frame = background.clone();
    const int cx = 40 + 3 * i;
    const int bottom = 100 - (i % 3 == 0 ? 2 : 0);
    cv::circle(frame, cv::Point(cx, bottom - 44), 6, cv::Scalar(200), cv::FILLED);
    cv::rectangle(frame, cv::Rect(cx - 7, bottom - 38, 15, 38), cv::Scalar(30), cv::FILLED);
    cv::line(frame, cv::Point(cx - 7, bottom - 30), cv::Point(cx + 7, bottom - 20), cv::Scalar(170), 2);
    cv::Mat n(frame.size(), CV_32F);
    cv::randn(n, 0, 2);
    cv::Mat noisy;
    frame.convertTo(noisy, CV_32F);
    noisy += n;
    noisy.convertTo(frame, CV_8U);
    frames.push_back(frame);
    true_center_x->push_back(cx + 0.5);
  }
  return frames;
}

TEST(PersonLocatorTest, FollowsAWalkingFigure) {
  std::vector<double> truth;
  const std::vector<cv::Mat> frames = WalkingFigure(&truth);
  const LocatedPerson person = LocatePerson(frames, PersonLocatorOptions());
  ASSERT_EQ(person.boxes.size(), frames.size());
  EXPECT_EQ(person.frames_with_blob, 30);
  // Head top (bottom - 50) to bottom (100): about 51 px, the maximum over frames.
  EXPECT_NEAR(person.height_px, 51, 2);
  double worst = 0;
  for (size_t i = 0; i < frames.size(); ++i) {
    worst = std::max(worst, std::abs(person.boxes[i].CenterX() - truth[i]));
    EXPECT_NEAR(person.boxes[i].h, person.height_px, 1e-9);
  }
  EXPECT_LT(worst, 3.0);
  EXPECT_NEAR(person.boxes[0].Bottom(), 99, 2);
}

// Boxes whose centres jitter by up to 4 px (as when an arm stretches the box)
// are brought back to the figure's mid line by correlation.
TEST(PersonLocatorTest, RefineMidLinesRemovesBoxJitter) {
  std::vector<double> truth;
  const std::vector<cv::Mat> frames = WalkingFigure(&truth);
  std::vector<BoxPx> boxes;
  for (size_t i = 0; i < frames.size(); ++i) {
    const double jitter = i % 4 == 1 ? 4.0 : (i % 4 == 3 ? -3.0 : 0.0);  // Median 0.
    boxes.push_back(BoxPx{truth[i] + jitter - 10, 50, 20, 50});
  }
  const std::vector<BoxPx> refined = RefineMidLines(frames, boxes, 51, PersonLocatorOptions());
  ASSERT_EQ(refined.size(), boxes.size());
  double before = 0, after = 0;
  for (size_t i = 0; i < boxes.size(); ++i) {
    before = std::max(before, std::abs(boxes[i].CenterX() - truth[i]));
    after = std::max(after, std::abs(refined[i].CenterX() - truth[i]));
    EXPECT_EQ(refined[i].w, boxes[i].w);
    EXPECT_EQ(refined[i].y, boxes[i].y);
  }
  EXPECT_GE(before, 4.0);
  EXPECT_LE(after, 1.5);
}

TEST(PersonLocatorTest, NothingFoundIsEmpty) {
  std::vector<cv::Mat> frames(5, cv::Mat(50, 50, CV_8UC1, cv::Scalar(100)));
  const LocatedPerson person = LocatePerson(frames, PersonLocatorOptions());
  EXPECT_TRUE(person.boxes.empty());
  EXPECT_EQ(person.frames_with_blob, 0);
}

}  // namespace
}  // namespace vidx
