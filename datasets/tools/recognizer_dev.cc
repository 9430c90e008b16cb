// Developer tool for the recognizer (not the user CLI): evaluations and
// parameter sweeps on a data set, and speed measurements.
//
//   vidx_recognizer_dev eval  --weizmann DIR | --folder DIR  [--set name=value ...]
//   vidx_recognizer_dev sweep --weizmann DIR --parameter m|L|resolution [--csv FILE]
//   vidx_recognizer_dev bench [--video vtest.avi] [--weizmann DIR]
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "datasets/readers.h"
#include "recognizer/action_model.h"
#include "recognizer/evaluation.h"
#include "recognizer/feature_image.h"
#include "recognizer/normalization.h"
#include "recognizer/recognizer.h"
#include "recognizer/sweep_plot.h"

namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

vidx::StatusOr<std::vector<vidx::LabelledClip>> LoadClips(const std::string& weizmann,
                                                          const std::string& folder) {
  if (!weizmann.empty()) return vidx::ReadWeizmannSubset(weizmann);
  return vidx::ReadClipFolder(folder);
}

int Fail(const vidx::Status& status) {
  std::cerr << status.ToString() << "\n";
  return 1;
}

// eval: leave-one-group-out evaluation, with the clips MDA gets wrong.
int RunEval(const std::string& weizmann, const std::string& folder, const vidx::RecognizerOptions& options,
            const vidx::EvaluationProtocol& protocol) {
  auto start = Clock::now();
  auto clips = LoadClips(weizmann, folder);
  if (!clips.ok()) return Fail(clips.status());
  std::printf("loaded %zu clips in %.2f s\n", clips->size(), Seconds(start));
  start = Clock::now();
  auto report = vidx::Evaluate(*clips, options, protocol);
  if (!report.ok()) return Fail(report.status());
  std::printf("%s", vidx::FormatEvaluationReport(*report).c_str());
  for (const vidx::ClipOutcome& c : report->clips) {
    if (c.predicted.back() != c.label) {
      std::printf("MDA wrong: %s (%s) -> %s\n", c.source.c_str(), c.label.c_str(),
                  c.predicted.back().c_str());
    }
  }
  std::printf("evaluation took %.2f s\n", Seconds(start));
  return 0;
}

// sweep: one parameter over its values, as CSV (and a plot beside --csv).
int RunSweep(const std::string& weizmann, const std::string& folder, const std::string& parameter,
             const std::string& values, const std::string& csv, const vidx::RecognizerOptions& options,
             const vidx::EvaluationProtocol& protocol) {
  auto clips = LoadClips(weizmann, folder);
  if (!clips.ok()) return Fail(clips.status());
  auto which = vidx::ParseSweepParameter(parameter);
  if (!which.ok()) return Fail(which.status());
  std::vector<std::string> list = vidx::DefaultSweepValues(*which);
  if (!values.empty()) {
    list.clear();
    std::stringstream stream(values);
    std::string v;
    while (std::getline(stream, v, ',')) list.push_back(v);
  }
  auto start = Clock::now();
  auto rows = vidx::Sweep(*clips, options, protocol, *which, list);
  if (!rows.ok()) return Fail(rows.status());
  const std::string text = vidx::SweepRowsToCsv(*rows);
  std::printf("%s", text.c_str());
  if (!csv.empty()) {
    std::ofstream(csv) << text;
    cv::imwrite(csv + ".png", vidx::PlotSweep(*rows));
  }
  std::printf("sweep took %.2f s\n", Seconds(start));
  return 0;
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
        cv::Mat small = vidx::ResizeFeatureImage(f, options.normalization.width_px,
                                                 options.normalization.height_px);
        count += small.rows > 0;
      }
    }
    const double s = Seconds(start);
    std::printf("feature images (768x576 frame, 200-px person, resized to %dx%d): %d in %.3f s = "
                "%.0f per second\n",
                options.normalization.width_px, options.normalization.height_px, count, s,
                count / s);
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
    std::printf("classify one 2-s clip (50 frames 768x576, MD+MAD+MDA against %zu references): "
                "%.2f ms\n",
                model->references.size(), 1000 * Seconds(start) / repeats);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("vidx recognizer developer tool");
  app.require_subcommand(1);
  std::string weizmann, folder, parameter = "m", csv, video, values;
  std::vector<std::string> settings;
  for (CLI::App* sub : {app.add_subcommand("eval", "leave-one-group-out evaluation"),
                        app.add_subcommand("sweep", "parameter sweep"),
                        app.add_subcommand("bench", "speed")}) {
    sub->add_option("--weizmann", weizmann, "weizmann-subset folder");
    sub->add_option("--folder", folder, "DATASET/LABEL/clip folder");
    sub->add_option("--set", settings, "option override, dotted.name=value");
  }
  app.get_subcommand("sweep")->add_option("--parameter", parameter, "m, L or resolution");
  app.get_subcommand("sweep")->add_option("--values", values, "comma-separated values");
  app.get_subcommand("sweep")->add_option("--csv", csv, "CSV output file");
  app.get_subcommand("bench")->add_option("--video", video, "768x576 video (vtest.avi)");
  CLI11_PARSE(app, argc, argv);

  vidx::RecognizerOptions options;
  std::string overrides;
  for (const std::string& s : settings) overrides += s + "\n";
  if (vidx::Status s = vidx::OptionsFromText(overrides, &options); !s.ok()) return Fail(s);
  if (vidx::Status s = options.Validate(); !s.ok()) return Fail(s);
  vidx::EvaluationProtocol protocol;

  if (app.got_subcommand("eval")) return RunEval(weizmann, folder, options, protocol);
  if (app.got_subcommand("sweep")) return RunSweep(weizmann, folder, parameter, values, csv, options, protocol);
  return RunBench(weizmann, video, options);
}
