#include "tracker/background_model.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "core/options_json.h"
#include "tracker/tracker_options.h"

namespace vidx {
namespace {

// Options that make the threshold the thesis's: max fluctuation + margin, no clamping.
BackgroundParams ThesisOptions() {
  BackgroundParams o;
  o.blur_sigma_px = 0;
  o.options.use_color = false;
  o.options.fluctuation_temporal_quantile = 1.0;
  o.options.fluctuation_spatial_quantile = 1.0;
  o.options.threshold_scale = 1.0;
  o.options.threshold_margin_gray = 2.0;
  o.options.min_threshold_gray = 0;
  o.options.max_threshold_gray = 255;
  o.update_rate = 0;
  return o;
}

std::vector<cv::Mat> EmptyTraining() {
  // Nine frames of a flat grey 100 scene; one pixel fluctuates to 107 in one
  // frame and another to 96 in another: the largest fluctuation is 7.
  std::vector<cv::Mat> frames(9);
  for (cv::Mat& f : frames) f = cv::Mat(40, 60, CV_8UC3, cv::Scalar::all(100));
  frames[2].at<cv::Vec3b>(10, 10) = cv::Vec3b(107, 107, 107);
  frames[5].at<cv::Vec3b>(20, 30) = cv::Vec3b(96, 96, 96);
  return frames;
}

TEST(BackgroundModelTest, ThresholdFromEmptyTrainingPeriodIsMaxFluctuationPlusMargin) {
  BackgroundModel model(ThesisOptions());
  model.Learn(EmptyTraining());
  // Median background is 100 everywhere; max |I - B| = 7; threshold = 7 + 2.
  EXPECT_DOUBLE_EQ(model.threshold_gray(), 9.0);
  EXPECT_FLOAT_EQ(model.background().at<float>(10, 10), 100.0f);
}

// The fraction of pixels of fresh noise frames that the model learnt on
// noise frames marks as foreground: Gaussian sensor noise of one sigma, in
// independent colour channels or in grey footage decoded to BGR.
double FalseAlarmsOnNoise(bool grey) {
  cv::RNG rng(7);
  auto noise_frame = [&rng, grey] {
    cv::Mat frame(240, 320, CV_8UC3);
    if (grey) {
      cv::Mat intensity(frame.size(), CV_8UC1);
      rng.fill(intensity, cv::RNG::NORMAL, 128, 20);
      cv::cvtColor(intensity, frame, cv::COLOR_GRAY2BGR);
    } else {
      rng.fill(frame, cv::RNG::NORMAL, 128, 20);
    }
    return frame;
  };
  BackgroundParams o;
  o.blur_sigma_px = 0;
  o.options.fluctuation_spatial_quantile = 0.5;
  o.options.threshold_scale = 2.0;
  o.options.threshold_margin_gray = 0;
  o.options.min_threshold_gray = 0;
  o.options.max_threshold_gray = 255;
  o.morphology_kernel_px = 1;
  o.update_rate = 0;
  o.options.gain_tolerance = 1;
  o.options.grey_texture = false;  // The intensity's own threshold.
  BackgroundModel model(o);
  std::vector<cv::Mat> training(25);
  for (cv::Mat& f : training) f = noise_frame();
  model.Learn(training);
  EXPECT_EQ(model.effective_channels(), grey ? 1 : 3);
  double fraction = 0;
  for (int i = 0; i < 5; ++i) fraction += cv::countNonZero(model.Apply(noise_frame())) / 5.0 / (240.0 * 320.0);
  return fraction;
}

// Grey pixels fluctuate less than the largest of three colour channels for
// the same noise; the threshold makes up for it, so grey footage does not
// get more false foreground than colour footage.
TEST(BackgroundModelTest, GreyFootageGetsTheFalseAlarmRateOfColour) {
  const double colour = FalseAlarmsOnNoise(false);
  const double grey = FalseAlarmsOnNoise(true);
  EXPECT_GT(colour, 0.01);
  EXPECT_LT(colour, 0.1);
  EXPECT_NEAR(grey / colour, 1.0, 0.35) << "colour " << colour << ", grey " << grey;
}

// The per-pixel quantiles against a plain sort of every pixel's samples, on
// random frames (colour), for a short and a long training period.
TEST(BackgroundModelTest, LearnedMedianAndThresholdMatchSortedSamples) {
  for (int n : {7, 300}) {
    cv::RNG rng(n);
    std::vector<cv::Mat> frames(static_cast<size_t>(n));
    for (cv::Mat& f : frames) {
      f.create(9, 11, CV_8UC3);
      rng.fill(f, cv::RNG::UNIFORM, 0, 256);
    }
    BackgroundParams o = ThesisOptions();
    o.options.use_color = true;
    o.options.fluctuation_temporal_quantile = 0.7;
    o.options.fluctuation_spatial_quantile = 0.9;
    o.options.max_threshold_gray = 1000;  // No clamping.
    BackgroundModel model(o);
    model.Learn(frames);
    auto kth = [](std::vector<int> v, double q) {
      const size_t k =
          q <= 0 ? 0 : std::min(v.size() - 1, static_cast<size_t>(std::max(0.0, std::ceil(q * v.size()) - 1)));
      std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
      return v[k];
    };
    std::vector<int> fluctuations;
    for (int r = 0; r < 9; ++r) {
      for (int c = 0; c < 11; ++c) {
        std::vector<int> deviation(static_cast<size_t>(n), 0);
        for (int k = 0; k < 3; ++k) {
          std::vector<int> samples;
          for (const cv::Mat& f : frames) samples.push_back(f.at<cv::Vec3b>(r, c)[k]);
          const int median = kth(samples, 0.5);
          ASSERT_EQ(model.background().at<cv::Vec3f>(r, c)[k], static_cast<float>(median)) << r << "," << c;
          for (int t = 0; t < n; ++t) deviation[t] = std::max(deviation[t], std::abs(samples[t] - median));
        }
        fluctuations.push_back(kth(deviation, 0.7));
      }
    }
    EXPECT_DOUBLE_EQ(model.threshold_gray(), kth(fluctuations, 0.9) + 2.0) << n << " frames";
  }
}

TEST(BackgroundModelTest, MedianIgnoresAPersonPassingDuringTraining) {
  std::vector<cv::Mat> frames = EmptyTraining();
  // A bright "person" sits on a 5x5 patch in 3 of 9 frames.
  for (int t : {0, 1, 2}) frames[static_cast<size_t>(t)](cv::Rect(40, 5, 5, 5)).setTo(cv::Scalar::all(220));
  BackgroundParams o = ThesisOptions();
  o.options.fluctuation_temporal_quantile = 0.6;  // Per pixel, the 6th of 9 deviations.
  BackgroundModel model(o);
  model.Learn(frames);
  EXPECT_FLOAT_EQ(model.background().at<float>(7, 42), 100.0f);
  // Patch pixels deviate by 120 in 3 frames, 0 in 6: the 0.6 quantile is 0.
  // Other pixels' 0.6 quantile is 0, so the threshold is just the margin.
  EXPECT_DOUBLE_EQ(model.threshold_gray(), 2.0);
}

TEST(BackgroundModelTest, ForegroundAboveThresholdOnlyAndSurvivesOpening) {
  BackgroundModel model(ThesisOptions());
  model.Learn(EmptyTraining());
  cv::Mat frame(40, 60, CV_8UC3, cv::Scalar::all(100));
  frame(cv::Rect(5, 5, 10, 12)).setTo(cv::Scalar::all(130));   // +30: foreground.
  frame(cv::Rect(30, 5, 10, 12)).setTo(cv::Scalar::all(108));  // +8 < 9: background.
  frame.at<cv::Vec3b>(30, 50) = cv::Vec3b(200, 200, 200);      // Lone pixel: removed by erosion.
  const cv::Mat mask = model.Apply(frame);
  ASSERT_EQ(mask.type(), CV_8UC1);
  EXPECT_EQ(cv::countNonZero(mask), 10 * 12);
  EXPECT_EQ(cv::countNonZero(mask(cv::Rect(5, 5, 10, 12))), 120);
}

TEST(BackgroundModelTest, GlobalLightChangeLeavesOnlyThePersonInTheMask) {
  // The whole scene brightens by 30% (a cloud passes, the exposure changes)
  // while a person stands on a 10 x 12 patch.
  cv::Mat frame(40, 60, CV_8UC3, cv::Scalar::all(130));
  frame(cv::Rect(5, 5, 10, 12)).setTo(cv::Scalar::all(220));
  BackgroundParams o = ThesisOptions();
  BackgroundModel compensated(o);
  compensated.Learn(EmptyTraining());
  const cv::Mat mask = compensated.Apply(frame);
  EXPECT_NEAR(compensated.gain(), 1.3, 0.01);
  EXPECT_EQ(cv::countNonZero(mask), 10 * 12);
  o.options.gain_tolerance = 1;  // Off: the whole frame is foreground.
  BackgroundModel plain(o);
  plain.Learn(EmptyTraining());
  EXPECT_EQ(cv::countNonZero(plain.Apply(frame)), 40 * 60);
}

// Grey footage (BGR frames without colour): a striped person whose mean grey
// is the background's, 8 grey levels off it, under a threshold of 12.
struct StripedPerson {
  BackgroundParams params;
  std::vector<cv::Mat> training = std::vector<cv::Mat>(9, cv::Mat(60, 80, CV_8UC3, cv::Scalar::all(120)));
  cv::Mat frame = cv::Mat(60, 80, CV_8UC3, cv::Scalar::all(120));
  cv::Rect person{20, 10, 16, 40};

  StripedPerson() {
    params.blur_sigma_px = 0;
    params.morphology_kernel_px = 1;
    params.update_rate = 0;
    params.options.min_threshold_gray = 12;
    for (int x = person.x; x < person.x + person.width; ++x) {
      frame(cv::Rect(x, person.y, 1, person.height)).setTo(cv::Scalar::all((x / 2) % 2 == 0 ? 112 : 128));
    }
  }
  // Foreground pixels inside the person and outside a one-pixel ring round it.
  std::pair<int, int> Found(const cv::Mat& mask) const {
    const cv::Rect ring(person.x - 1, person.y - 1, person.width + 2, person.height + 2);
    return {cv::countNonZero(mask(person)), cv::countNonZero(mask) - cv::countNonZero(mask(ring))};
  }
};

TEST(BackgroundModelTest, GreyTextureFindsAPersonOfTheBackgroundsGrey) {
  StripedPerson scene;
  BackgroundModel textured(scene.params);
  textured.Learn(scene.training);
  EXPECT_EQ(textured.effective_channels(), 3);
  const auto [inside, outside] = scene.Found(textured.Apply(scene.frame));
  EXPECT_GT(inside, scene.person.area() / 2);
  EXPECT_EQ(outside, 0);
  scene.params.options.grey_texture = false;
  BackgroundModel plain(scene.params);
  plain.Learn(scene.training);
  EXPECT_EQ(plain.effective_channels(), 1);
  EXPECT_EQ(cv::countNonZero(plain.Apply(scene.frame)), 0);
}

TEST(BackgroundModelTest, GreyTextureFollowsAGlobalLightChange) {
  StripedPerson scene;
  cv::Mat brighter;
  scene.frame.convertTo(brighter, -1, 1.3);  // The gradients brighten too.
  BackgroundModel model(scene.params);
  model.Learn(scene.training);
  const auto [inside, outside] = scene.Found(model.Apply(brighter));
  EXPECT_NEAR(model.gain(), 1.3, 0.01);
  EXPECT_GT(inside, scene.person.area() / 2);
  EXPECT_EQ(outside, 0);
}

TEST(BackgroundModelTest, SlowUpdateOnlyAtBackgroundPixels) {
  BackgroundParams o = ThesisOptions();
  o.update_rate = 0.1;
  BackgroundModel model(o);
  model.Learn(EmptyTraining());
  cv::Mat frame(40, 60, CV_8UC3, cv::Scalar::all(105));       // +5 < 9: background, drifts.
  frame(cv::Rect(5, 5, 10, 12)).setTo(cv::Scalar::all(150));  // Foreground: not learned.
  model.Apply(frame);
  // B <- 0.9 * 100 + 0.1 * 105 = 100.5 at background pixels.
  EXPECT_NEAR(model.background().at<float>(30, 40), 100.5f, 1e-4);
  EXPECT_FLOAT_EQ(model.background().at<float>(10, 10), 100.0f);
}

}  // namespace
}  // namespace vidx

namespace vidx {
namespace {

TEST(BackgroundModelTest, Mog2AndKnnBehindTheSameInterface) {
  for (BackgroundMethod method : {BackgroundMethod::kMog2, BackgroundMethod::kKnn}) {
    BackgroundParams o;
    o.options.method = method;
    o.blur_sigma_px = 0;
    BackgroundModel model(o);
    std::vector<cv::Mat> training(30, cv::Mat(40, 60, CV_8UC3, cv::Scalar(100, 110, 120)));
    model.Learn(training);
    cv::Mat frame(40, 60, CV_8UC3, cv::Scalar(100, 110, 120));
    frame(cv::Rect(10, 10, 12, 15)).setTo(cv::Scalar(20, 200, 30));
    const cv::Mat mask = model.Apply(frame);
    EXPECT_EQ(cv::countNonZero(mask(cv::Rect(10, 10, 12, 15))), 12 * 15) << NameOf(method);
    EXPECT_EQ(cv::countNonZero(mask), 12 * 15) << NameOf(method);
  }
}

TEST(BackgroundModelTest, MethodsAreReadByName) {
  TrackerOptions options;
  ASSERT_TRUE(OptionsFromJson(nlohmann::json::parse(R"({"background": {"method": "knn"}})"), &options).ok());
  EXPECT_EQ(options.background.method, BackgroundMethod::kKnn);
  EXPECT_EQ(OptionsToJson(options)["background"]["method"], "knn");
  const Status bad = OptionsFromJson(nlohmann::json::parse(R"({"background": {"method": "median"}})"), &options);
  EXPECT_EQ(bad.message(), "option background.method must be thesis, mog2 or knn, got 'median'");
  EXPECT_EQ(options.background.method, BackgroundMethod::kKnn);
}

}  // namespace
}  // namespace vidx
