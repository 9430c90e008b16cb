// Developer tool: the recognizer on mocap-bandai takes rendered by synth/
// (renderings of real motion capture, not real video), leave-one-
// recording-group-out. Renders clip by clip and keeps only the features.
//
//   vidx_mocap_eval_dev --mocap DIR [--labels a,b,...] [--plate vtest.avi]
//       [--variants N] [--sweep m|L] [--csv FILE] [--set name=value ...]
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include <CLI/CLI.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/options.h"
#include "recognizer/action_model.h"
#include "recognizer/evaluation.h"
#include "recognizer/recognizer.h"
#include "recognizer/sweep_plot.h"
#include "synth/mocap_dataset.h"

namespace {
using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}
int Fail(const vidx::Status& status) {
  std::cerr << status.ToString() << "\n";
  return 1;
}
// Renders every selected take and keeps its features (with `opts`); the
// first frame of every 20th clip goes to `dump` when given.
vidx::StatusOr<std::vector<vidx::LabelledFeatures>> CollectFeatures(const std::string& mocap,
                                                                   const vidx::MocapDatasetOptions& render,
                                                                   const std::vector<cv::Mat>& plates,
                                                                   const std::string& dump,
                                                                   const vidx::RecognizerOptions& opts, bool verbose) {
  std::vector<vidx::LabelledFeatures> samples;
  std::map<std::string, int> counts;
  auto start = Clock::now();
  double frames = 0;
  vidx::Status failure;
  vidx::Status status = vidx::ForEachMocapClip(mocap, render, plates, [&](vidx::MocapClip&& m) {
    vidx::LabelledClip clip = vidx::ToLabelledClip(std::move(m));
    frames += clip.frames.size();
    if (!dump.empty() && samples.size() % 20 == 0) {
      cv::imwrite(dump + std::to_string(samples.size()) + "_" + clip.label + ".png",
                  clip.frames[clip.frames.size() / 2]);
    }
    auto features = vidx::ExtractActionFeatures(clip, opts);
    if (!features.ok()) {
      failure = features.status();
      return false;
    }
    ++counts[clip.label + " dir " + std::to_string(features->travel_direction)];
    samples.push_back({clip.label, clip.group, clip.source, std::move(*features)});
    return true;
  });
  VIDX_RETURN_IF_ERROR(status);
  VIDX_RETURN_IF_ERROR(failure);
  if (verbose) {
    std::printf("rendered %zu clips (%.0f frames) and their features in %.1f s\n",
                samples.size(), frames, Seconds(start));
    for (const auto& [key, count] : counts) std::printf("  %s: %d\n", key.c_str(), count);
    std::map<std::string, int> groups;
    for (const auto& sample : samples) ++groups[sample.group];
    for (const auto& [g, n] : groups) std::printf("  group %s: %d clips\n", g.c_str(), n);
  }
  return samples;
}

// Prints the sweep rows as CSV and, with `csv`, writes them and their plot.
void WriteSweep(const std::vector<vidx::SweepRow>& rows, const std::string& csv) {
  const std::string text = vidx::SweepRowsToCsv(rows);
  std::printf("%s", text.c_str());
  if (!csv.empty()) {
    std::ofstream(csv) << text;
    cv::imwrite(csv + ".png", vidx::PlotSweep(rows));
  }
}

// The resolution sweep: features depend on the resolution, so every value renders again.
int RunResolutionSweep(const std::string& mocap, const vidx::MocapDatasetOptions& render,
                       const std::vector<cv::Mat>& plates, const std::string& dump,
                       const vidx::RecognizerOptions& options, const std::string& csv) {
  std::vector<vidx::SweepRow> rows;
  for (const std::string& value : vidx::DefaultSweepValues(vidx::SweepParameter::kResolution)) {
    vidx::RecognizerOptions changed = options;
    const size_t x = value.find('x');
    changed.normalization.width_px = std::stoi(value.substr(0, x));
    changed.normalization.height_px = std::stoi(value.substr(x + 1));
    auto samples = CollectFeatures(mocap, render, plates, dump, changed, false);
    if (!samples.ok()) return Fail(samples.status());
    auto report = vidx::EvaluateFeatures(*samples, changed, vidx::EvaluationProtocol());
    if (!report.ok()) return Fail(report.status());
    for (const vidx::ClassifierReport& c : report->classifiers) {
      rows.push_back({"resolution", value, vidx::ClassifierName(c.kind), c.accuracy,
                      c.top2_accuracy, report->eigenvectors, report->variance_share});
    }
    std::printf("%s done\n", value.c_str());
  }
  WriteSweep(rows, csv);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("recognizer on rendered mocap-bandai");
  std::string mocap, labels =
      "walk,run,dash,walk-left,walk-right,walk-back,wave-right-hand,wave-both-hands,"
      "raise-up-both-hands,bow";
  std::string plate, sweep, csv, dump;
  int variants = 1;
  double max_seconds = 3;
  std::vector<std::string> settings, render_settings;
  app.add_option("--render-set", render_settings, "synth MocapDatasetOptions field, dotted.name=value");
  app.add_option("--mocap", mocap, "mocap-bandai folder")->required();
  app.add_option("--labels", labels, "labels to render");
  app.add_option("--plate", plate, "video whose median is a background plate");
  app.add_option("--variants", variants, "renderings per take");
  app.add_option("--max-seconds", max_seconds, "longest clip, s");
  app.add_option("--sweep", sweep, "m, L or resolution");
  app.add_option("--csv", csv, "sweep CSV output");
  app.add_option("--dump", dump, "write the first frame of every 20th clip as PNG with this prefix");
  app.add_option("--set", settings, "recognizer option, dotted.name=value");
  CLI11_PARSE(app, argc, argv);

  vidx::RecognizerOptions options;
  std::string overrides;
  for (const std::string& s : settings) overrides += s + "\n";
  if (vidx::Status s = vidx::OptionsFromText(overrides, &options); !s.ok()) return Fail(s);
  if (vidx::Status s = options.Validate(); !s.ok()) return Fail(s);

  vidx::MocapDatasetOptions render;
  render.labels = labels;
  render.variants_per_take = variants;
  render.max_seconds = max_seconds;
  for (const std::string& setting : render_settings) {
    const size_t eq = setting.find('=');
    bool found = false;
    vidx::ForEachOption(render, [&](const std::string& name, auto& value, const char*) {
      if (eq == std::string::npos || name != setting.substr(0, eq)) return;
      std::istringstream in(setting.substr(eq + 1));
      in >> std::boolalpha >> value;
      found = !in.fail();
    });
    if (!found) return Fail(vidx::Status::InvalidArgument("bad --render-set " + setting));
  }
  std::vector<cv::Mat> plates;
  if (!plate.empty()) {
    auto p = vidx::MedianBackgroundPlate(plate);
    if (!p.ok()) return Fail(p.status());
    plates.push_back(*p);
  }
  if (sweep == "resolution") return RunResolutionSweep(mocap, render, plates, dump, options, csv);
  auto collected = CollectFeatures(mocap, render, plates, dump, options, true);
  if (!collected.ok()) return Fail(collected.status());
  const std::vector<vidx::LabelledFeatures>& samples = *collected;
  auto start = Clock::now();

  vidx::EvaluationProtocol protocol;
  if (!sweep.empty()) {
    auto which = vidx::ParseSweepParameter(sweep);
    if (!which.ok()) return Fail(which.status());
    auto rows = vidx::SweepFeatures(samples, options, protocol, *which,
                                    vidx::DefaultSweepValues(*which));
    if (!rows.ok()) return Fail(rows.status());
    WriteSweep(*rows, csv);
  } else {
    auto report = vidx::EvaluateFeatures(samples, options, protocol);
    if (!report.ok()) return Fail(report.status());
    std::printf("%s", vidx::FormatEvaluationReport(*report).c_str());
    for (const vidx::ClipOutcome& c : report->clips) {
      if (c.predicted.back() != c.label) {
        std::printf("MDA wrong: %s [%s] (%s) -> %s\n", c.source.c_str(), c.group.c_str(),
                    c.label.c_str(), c.predicted.back().c_str());
      }
    }
  }
  std::printf("evaluation took %.1f s\n", Seconds(start));
  return 0;
}
