// Developer tool for the recognizer (not the user CLI): its speed. Accuracy
// and parameter sweeps are `vidx eval actions DATASET [--sweep m|L|resolution]`.
//
//   vidx_recognizer_dev bench [--video vtest.avi] [--weizmann DIR] [--set name=value ...]
#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "datasets/readers.h"
#include "recognizer/action_model.h"
#include "recognizer/feature_image.h"
#include "recognizer/normalization.h"
#include "recognizer/recognizer.h"

namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) { return std::chrono::duration<double>(Clock::now() - since).count(); }

int Fail(const vidx::Status& status) {
  std::cerr << status.ToString() << "\n";
  return 1;
}

// Frames for the bench: the first 200 of `video`, or a synthetic walker.
std::vector<cv::Mat> BenchFrames(const std::string& video) {
  std::vector<cv::Mat> frames;
  if (!video.empty()) {
    cv::VideoCapture capture(video);
    cv::Mat frame, gray;
    while (frames.size() < 200 && capture.read(frame)) {
      cv::cvtColor(frame, gray, cv::COLOR_BGR2GRAY);
      frames.push_back(gray.clone());
    }
  }
  if (frames.empty()) {
    for (int i = 0; i < 200; ++i) {
      cv::Mat frame(576, 768, CV_8UC1);
      cv::randu(frame, 80, 120);
      cv::rectangle(frame, cv::Rect(100 + 3 * i, 300, 60, 200), cv::Scalar(30), cv::FILLED);
      frames.push_back(frame);
    }
  }
  return frames;
}

// bench: feature images per second at 768x576 (person 200 px tall), and
// the time to classify one 2-second clip (50 frames at 25 fps).
int RunBench(const std::string& weizmann, const std::string& video, const vidx::RecognizerOptions& options) {
  const std::vector<cv::Mat> frames = BenchFrames(video);
  std::printf("frames: %zu of %dx%d\n", frames.size(), frames[0].cols, frames[0].rows);
  std::vector<vidx::BoxPx> boxes;
  for (size_t i = 0; i < frames.size(); ++i) {
    boxes.push_back(vidx::BoxPx{300.0 + 2.0 * static_cast<double>(i % 100), 250, 70, 200});
  }
  {
    vidx::FeatureImageExtractor extractor(options.feature);
    auto start = Clock::now();
    int count = 0;
    for (int repeat = 0; repeat < 5; ++repeat) {
      extractor.Reset();
      for (size_t i = 0; i < frames.size(); ++i) {
        cv::Mat f = extractor.Feed(frames[i], boxes[i]);
        if (f.empty()) continue;
        cv::Mat small = vidx::ResizeFeatureImage(f, options.normalization.width_px, options.normalization.height_px);
        count += small.rows > 0;
      }
    }
    const double s = Seconds(start);
    std::printf(
        "feature images (768x576 frame, 200-px person, resized to %dx%d): %d in %.3f s = "
        "%.0f per second\n",
        options.normalization.width_px, options.normalization.height_px, count, s, count / s);
  }
  if (!weizmann.empty()) {
    auto clips = vidx::ReadWeizmannSubset(weizmann);
    if (!clips.ok()) return Fail(clips.status());
    auto start = Clock::now();
    auto model = vidx::Train(*clips, options);
    if (!model.ok()) return Fail(model.status());
    std::printf("training on %zu clips: %.3f s; model %zu bytes\n", clips->size(), Seconds(start),
                vidx::SerializeActionModel(*model).size());
    vidx::ActionRecognizer recognizer(*model);
    vidx::LabelledClip clip;
    clip.frames.assign(frames.begin(), frames.begin() + 50);
    clip.boxes.assign(boxes.begin(), boxes.begin() + 50);
    start = Clock::now();
    const int repeats = 20;
    for (int r = 0; r < repeats; ++r) {
      auto result = recognizer.Classify(clip);
      if (!result.ok()) return Fail(result.status());
    }
    std::printf(
        "classify one 2-s clip (50 frames 768x576, MD+MAD+MDA against %zu references): "
        "%.2f ms\n",
        model->references.size(), 1000 * Seconds(start) / repeats);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("vidx recognizer developer tool");
  app.require_subcommand(1);
  std::string weizmann, video;
  std::vector<std::string> settings;
  CLI::App* bench = app.add_subcommand("bench", "speed");
  bench->add_option("--weizmann", weizmann, "weizmann-subset folder (adds training and classification times)");
  bench->add_option("--set", settings, "option override, dotted.name=value");
  bench->add_option("--video", video, "768x576 video (vtest.avi)");
  CLI11_PARSE(app, argc, argv);

  vidx::RecognizerOptions options;
  std::string overrides;
  for (const std::string& s : settings) overrides += s + "\n";
  if (vidx::Status s = vidx::OptionsFromText(overrides, &options); !s.ok()) return Fail(s);
  if (vidx::Status s = options.Validate(); !s.ok()) return Fail(s);
  return RunBench(weizmann, video, options);
}
