#include "recognizer/recognizer.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "recognizer/evaluation.h"
#include "recognizer/sweep_plot.h"

namespace vidx {
namespace {

enum class Motion { kMarch, kWave, kSideStep };

// A stick figure 40 px tall on a noisy background, 36 frames.
//  - kMarch: travels in `direction` at 1.5 px/frame swinging its legs, one
//    arm pointing forward (so a left-travelling march is the mirror image of
//    a right-travelling one, not the same image);
//  - kWave: in place, waving the right arm;
//  - kSideStep: travels in `direction`, legs opening and closing sideways
//    (stepping to the left and to the right are mirror twins).
LabelledClip Synthetic(const std::string& label, Motion motion, int direction, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(0.85, 1.15);
  const double speed = 1.5 * jitter(rng), period = 12 * jitter(rng);
  const int body_gray = static_cast<int>(50 * jitter(rng));
  cv::RNG noise(seed);
  LabelledClip clip;
  clip.label = label;
  clip.group = "g" + std::to_string(seed % 3);
  clip.source = label + "#" + std::to_string(seed);
  const double h = 40, bottom = 55;
  const double x0 = direction > 0 ? 30 : direction < 0 ? 90 : 60;
  for (int i = 0; i < 36; ++i) {
    cv::Mat frame(64, 120, CV_8UC1);
    noise.fill(frame, cv::RNG::NORMAL, 150, 4);
    const double cx = x0 + (motion == Motion::kWave ? 0 : direction * speed * i);
    const double phase = 2 * M_PI * i / period;
    auto p = [&](double dx, double dy) {
      return cv::Point(static_cast<int>(std::lround(cx) + std::lround(dx)), static_cast<int>(std::lround(bottom - dy)));
    };
    const cv::Scalar color(body_gray);
    cv::circle(frame, p(0, 36), 4, color, cv::FILLED);
    cv::line(frame, p(0, 32), p(0, 18), color, 4);
    if (motion == Motion::kMarch) {
      cv::line(frame, p(0, 18), p(8 * std::sin(phase), 0), color, 3);
      cv::line(frame, p(0, 18), p(-8 * std::sin(phase), 0), color, 3);
      cv::line(frame, p(0, 28), p(direction * 11, 24), color, 2);
    } else if (motion == Motion::kWave) {
      cv::line(frame, p(0, 18), p(-4, 0), color, 3);
      cv::line(frame, p(0, 18), p(4, 0), color, 3);
      cv::line(frame, p(0, 28), p(10 * std::cos(phase), 28 + 10 * std::sin(phase)), color, 2);
    } else {
      const double open = 3 + 5 * std::abs(std::sin(phase / 2));
      // The leading leg (in the direction of travel) opens wider.
      cv::line(frame, p(0, 18), p(direction * (open + 2), 0), color, 3);
      cv::line(frame, p(0, 18), p(-direction * 3, 0), color, 3);
    }
    clip.frames.push_back(frame);
    // The drawn figure's axis is pixel column round(cx), which spans
    // [round(cx), round(cx) + 1): its centre is round(cx) + 0.5.
    clip.boxes.push_back(BoxPx{std::round(cx) + 0.5 - 10, bottom - h, 20, h});
  }
  return clip;
}

std::vector<LabelledClip> TrainingSet() {
  std::vector<LabelledClip> clips;
  for (unsigned seed = 1; seed <= 6; ++seed) {
    clips.push_back(Synthetic("march", Motion::kMarch, +1, seed));
    clips.push_back(Synthetic("wave", Motion::kWave, 0, 10 + seed));
    clips.push_back(Synthetic("walk-left", Motion::kSideStep, +1, 20 + seed));
    clips.push_back(Synthetic("walk-right", Motion::kSideStep, -1, 30 + seed));
  }
  return clips;
}

RecognizerOptions SmallOptions() {
  RecognizerOptions options;
  options.eigenspace.eigenvectors = 20;
  options.eigenspace.frames_per_sample = 6;
  return options;
}

TEST(RecognizerTest, TrainClassifyAndRoundTrip) {
  StatusOr<ActionModel> model = Train(TrainingSet(), SmallOptions());
  ASSERT_TRUE(model.ok()) << model.status().ToString();
  EXPECT_EQ(model->labels, (std::vector<std::string>{"march", "walk-left", "walk-right", "wave"}));
  EXPECT_EQ(model->num_eigenvectors(), 20);
  StatusOr<ActionModel> parsed = ParseActionModel(SerializeActionModel(*model));
  ASSERT_TRUE(parsed.ok()) << parsed.status().ToString();
  const ActionRecognizer recognizer(*parsed);
  for (auto [label, motion, direction] :
       {std::tuple{"march", Motion::kMarch, +1}, std::tuple{"wave", Motion::kWave, 0},
        std::tuple{"walk-left", Motion::kSideStep, +1}, std::tuple{"walk-right", Motion::kSideStep, -1}}) {
    for (unsigned seed = 100; seed < 103; ++seed) {
      StatusOr<Classification> result = recognizer.Classify(Synthetic("", motion, direction, seed));
      ASSERT_TRUE(result.ok()) << result.status().ToString();
      EXPECT_EQ(result->BestLabel(), label) << "seed " << seed;
      EXPECT_EQ(result->mda.size(), 4u);
      EXPECT_LT(result->mda[0].distance, result->mda[1].distance);
    }
  }
}

// reference_step_frames keeps every k-th point of each training clip's
// manifold (the first included), and the thinner model still recognises.
TEST(RecognizerTest, ReferenceStepThinsTheManifolds) {
  StatusOr<ActionModel> full = Train(TrainingSet(), SmallOptions());
  RecognizerOptions options = SmallOptions();
  options.eigenspace.reference_step_frames = 3;
  StatusOr<ActionModel> thin = Train(TrainingSet(), options);
  ASSERT_TRUE(full.ok() && thin.ok());
  ASSERT_EQ(full->references.size(), thin->references.size());
  for (size_t i = 0; i < full->references.size(); ++i) {
    const Eigen::MatrixXf& all = full->references[i].points;
    const Eigen::MatrixXf& kept = thin->references[i].points;
    ASSERT_EQ(kept.cols(), (all.cols() + 2) / 3);
    EXPECT_LT((kept.col(1) - all.col(3)).norm(), 1e-4f * all.col(3).norm());
  }
  const ActionRecognizer recognizer(*thin);
  StatusOr<Classification> result = recognizer.Classify(Synthetic("", Motion::kWave, 0, 100));
  ASSERT_TRUE(result.ok());
  EXPECT_EQ(result->BestLabel(), "wave");
  options.eigenspace.reference_step_frames = 0;
  EXPECT_FALSE(Train(TrainingSet(), options).ok());
}

// A march to the left is recognised from right-marching training clips by
// mirroring; without mirroring it is farther from its class.
TEST(RecognizerTest, LeftwardTravelIsMirrored) {
  StatusOr<ActionModel> model = Train(TrainingSet(), SmallOptions());
  ASSERT_TRUE(model.ok());
  const LabelledClip leftward = Synthetic("", Motion::kMarch, -1, 200);
  StatusOr<Classification> result = Classify(*model, leftward);
  ASSERT_TRUE(result.ok());
  EXPECT_EQ(result->travel_direction, -1);
  EXPECT_EQ(result->BestLabel(), "march");

  RecognizerOptions unmirrored_options = SmallOptions();
  unmirrored_options.direction.mirror_leftward = false;
  StatusOr<ActionModel> unmirrored = Train(TrainingSet(), unmirrored_options);
  ASSERT_TRUE(unmirrored.ok());
  StatusOr<Classification> plain = Classify(*unmirrored, leftward);
  ASSERT_TRUE(plain.ok());
  auto distance_to = [](const std::vector<RankedLabel>& ranked, const std::string& label) {
    for (const RankedLabel& r : ranked) {
      if (r.label == label) return r.distance;
    }
    return -1.0;
  };
  EXPECT_GT(distance_to(plain->mda, "march"), 1.2 * distance_to(result->mda, "march"));
}

// Stepping left and right are mirror twins: once mirrored they cannot be told
// apart, which is why they are directional labels by default.
TEST(RecognizerTest, DirectionalLabelsKeepMirrorTwinsApart) {
  RecognizerOptions options = SmallOptions();
  options.direction.directional_labels = "";
  StatusOr<ActionModel> model = Train(TrainingSet(), options);
  ASSERT_TRUE(model.ok());
  const ActionRecognizer recognizer(*model);
  StatusOr<Classification> result = recognizer.Classify(Synthetic("", Motion::kSideStep, -1, 300));
  ASSERT_TRUE(result.ok());
  ASSERT_GE(result->mda.size(), 2u);
  // The two side-step classes come first, at almost the same distance.
  EXPECT_TRUE(result->mda[0].label.rfind("walk-", 0) == 0 && result->mda[1].label.rfind("walk-", 0) == 0);
  const double twin_gap = result->mda[1].distance - result->mda[0].distance;

  StatusOr<Classification> directional =
      Classify(*Train(TrainingSet(), SmallOptions()), Synthetic("", Motion::kSideStep, -1, 300));
  ASSERT_TRUE(directional.ok());
  EXPECT_EQ(directional->BestLabel(), "walk-right");
  EXPECT_GT(directional->mda[1].distance - directional->mda[0].distance, 3 * twin_gap);
}

// A clip without boxes: the person is located (§4.3.2) and still recognised.
TEST(RecognizerTest, ClipWithoutBoxesIsLocated) {
  StatusOr<ActionModel> model = Train(TrainingSet(), SmallOptions());
  ASSERT_TRUE(model.ok());
  LabelledClip clip = Synthetic("", Motion::kMarch, +1, 500);
  clip.boxes.clear();
  StatusOr<Classification> result = Classify(*model, clip);
  ASSERT_TRUE(result.ok()) << result.status().ToString();
  EXPECT_EQ(result->BestLabel(), "march");
  EXPECT_EQ(result->travel_direction, 1);
  LabelledClip empty_scene;
  empty_scene.source = "empty-scene";
  empty_scene.frames.assign(10, cv::Mat(64, 120, CV_8UC1, cv::Scalar(150)));
  result = Classify(*model, empty_scene);
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.status().code(), Status::Code::kNotFound);
  EXPECT_NE(result.status().message().find("empty-scene"), std::string::npos);
}

// With constant box heights the online extractor gives the batch features.
TEST(RecognizerTest, OnlineFeaturesMatchBatch) {
  const LabelledClip clip = Synthetic("march", Motion::kMarch, -1, 400);
  const RecognizerOptions options = SmallOptions();
  StatusOr<ActionFeatures> batch = ExtractActionFeatures(clip, options);
  ASSERT_TRUE(batch.ok());
  OnlineActionFeatures online(options);
  for (size_t i = 0; i < clip.frames.size(); ++i) online.Feed(clip.frames[i], clip.boxes[i]);
  StatusOr<ActionFeatures> all = online.Features();
  ASSERT_TRUE(all.ok()) << all.status().ToString();
  EXPECT_TRUE(all->mirrored);
  ASSERT_EQ(all->images.cols(), batch->images.cols());
  EXPECT_LT((all->images - batch->images).norm(), 1e-4 * batch->images.norm());
  // A window: frames [10, 30) give 20 feature images.
  StatusOr<ActionFeatures> window = online.Features(10, 30);
  ASSERT_TRUE(window.ok());
  EXPECT_EQ(window->images.cols(), 20);
  EXPECT_EQ(window->frame_indices.front(), 10);
  EXPECT_FALSE(online.Features(0, 1).ok());  // Only the warm-up frame.
}

TEST(RecognizerTest, ErrorsNameTheClip) {
  LabelledClip empty;
  empty.source = "empty.avi";
  StatusOr<ActionModel> model = Train({empty}, RecognizerOptions());
  ASSERT_FALSE(model.ok());
  EXPECT_NE(model.status().message().find("empty.avi"), std::string::npos);

  LabelledClip one = Synthetic("march", Motion::kMarch, 1, 1);
  one.frames.resize(1);
  one.boxes.resize(1);
  model = Train({one}, RecognizerOptions());
  ASSERT_FALSE(model.ok());
  EXPECT_NE(model.status().message().find("too short"), std::string::npos);

  RecognizerOptions bad;
  bad.normalization.width_px = 0;
  model = Train(TrainingSet(), bad);
  ASSERT_FALSE(model.ok());
  EXPECT_NE(model.status().message().find("normalization.width_px"), std::string::npos);
}

// Leave-one-group-out over the synthetic set (three groups) and the sweep rows.
TEST(RecognizerTest, EvaluateAndSweep) {
  const std::vector<LabelledClip> clips = TrainingSet();
  StatusOr<EvaluationReport> report = Evaluate(clips, SmallOptions());
  ASSERT_TRUE(report.ok()) << report.status().ToString();
  EXPECT_EQ(report->groups.size(), 3u);
  const ClassifierReport& mda = report->For(ClassifierKind::kMinimumDistanceToAverage);
  EXPECT_EQ(mda.clips, 24);
  EXPECT_GE(mda.accuracy, 0.9);
  int total = 0;
  for (const auto& row : mda.confusion) {
    for (int count : row) total += count;
  }
  EXPECT_EQ(total, 24);
  StatusOr<std::vector<SweepRow>> rows =
      Sweep(clips, SmallOptions(), EvaluationProtocol(), SweepParameter::kEigenvectors, {"1", "5"});
  ASSERT_TRUE(rows.ok()) << rows.status().ToString();
  ASSERT_EQ(rows->size(), 6u);  // 2 values x 3 classifiers.
  EXPECT_EQ((*rows)[3].value, "5");
  EXPECT_EQ((*rows)[3].eigenvectors, 5);
  EXPECT_LT((*rows)[0].variance_share, (*rows)[3].variance_share);
  EXPECT_NE(SweepRowsToCsv(*rows).find("m,5,md,"), std::string::npos);
  const cv::Mat plot = PlotSweep(*rows);
  EXPECT_EQ(plot.size(), cv::Size(720, 440));
  EXPECT_EQ(plot.type(), CV_8UC3);
  EXPECT_LT(cv::mean(plot)[0], 255);  // Something was drawn.
  EXPECT_FALSE(Sweep(clips, SmallOptions(), EvaluationProtocol(), SweepParameter::kResolution, {"25by31"}).ok());
  EvaluationProtocol unknown;
  unknown.name = "k-fold";
  EXPECT_FALSE(Evaluate(clips, SmallOptions(), unknown).ok());
}

}  // namespace
}  // namespace vidx
