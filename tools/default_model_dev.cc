// vidx_default_model_dev: measures the default action model (models/README.md).
//   vidx_default_model_dev [--model build/models/default.vidxmodel | --train] [--mocap ../shared/data/mocap-bandai]
// Classifies (1) held-out procedural walk/run clips (other performers and
// appearance seed than training), (2) mocap-bandai takes rendered at the
// model's frame rate (side view; walk, run, dash = run, and other actions),
// whole clips and 1.5-s windows, and prints accuracy per classifier and the
// distribution of the primary classifier's best distance and margin
// (second best - best) for the rejection threshold. --train makes the model
// in-process from the DefaultModelOptions flags instead of loading it;
// --mocap.render.* (e.g. view_azimuth_offset_deg, view_elevation_deg) and
// --mocap-capture-fps render the mocap from another camera / capture rate.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/options.h"
#include "models/default_model.h"
#include "recognizer/recognizer.h"

namespace {

struct Tally {
  int total = 0;
  bool scored = false;                 // Its clips have a label the model knows.
  std::map<std::string, int> correct;  // By classifier name.
  std::vector<double> best, margin;    // Primary classifier.
  std::map<std::string, int> predicted;
};

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(v.size() - 1, lo + 1);
  return v[lo] + (pos - lo) * (v[hi] - v[lo]);
}

// What a clip of each mocap label should get from the model: FROM=TO pairs
// (--expect), the label itself otherwise, "" when the model does not know it
// (a rejection case).
struct Expectations {
  std::map<std::string, std::string> map;
  std::vector<std::string> model_labels;
  std::string operator()(const std::string& truth) const {
    const auto it = map.find(truth);
    const std::string label = it != map.end() ? it->second : truth;
    return std::find(model_labels.begin(), model_labels.end(), label) != model_labels.end() ? label : "";
  }
};

void Add(const vidx::Classification& c, const std::string& expected, Tally* t) {
  ++t->total;
  t->scored = !expected.empty();
  for (vidx::ClassifierKind kind :
       {vidx::ClassifierKind::kMinimumDistance, vidx::ClassifierKind::kMinimumAverageDistance,
        vidx::ClassifierKind::kMinimumDistanceToAverage}) {
    if (!c.Ranked(kind).empty() && c.Ranked(kind).front().label == expected) ++t->correct[vidx::NameOf(kind)];
  }
  const auto& r = c.Ranked();
  t->best.push_back(r.front().distance);
  t->margin.push_back(r.size() > 1 ? r[1].distance - r[0].distance : NAN);
  ++t->predicted[r.front().label];
}

void Print(const std::string& name, const Tally& t, bool accuracy) {
  std::printf("%-34s n %4d", name.c_str(), t.total);
  if (accuracy) {
    for (const char* k : {"md", "mad", "mda"}) {
      const auto it = t.correct.find(k);
      std::printf("  %s %5.1f%%", k, 100.0 * (it == t.correct.end() ? 0 : it->second) / std::max(1, t.total));
    }
  }
  std::printf("  | best min %.3f med %.3f p10 %.3f p90 %.3f | margin min %.3f med %.3f p10 %.3f p90 %.3f |",
              Quantile(t.best, 0), Quantile(t.best, 0.5), Quantile(t.best, 0.1), Quantile(t.best, 0.9),
              Quantile(t.margin, 0), Quantile(t.margin, 0.5), Quantile(t.margin, 0.1), Quantile(t.margin, 0.9));
  for (const auto& [label, n] : t.predicted) std::printf(" %s:%d", label.c_str(), n);
  std::printf("\n");
}

// Classifies the whole clip and its windows of `window` frames every `step` frames.
void ClassifyClip(const vidx::ActionRecognizer& recognizer, const vidx::LabelledClip& clip, const std::string& expected,
                  int window, int step, Tally* whole, Tally* windows, bool verbose = false) {
  vidx::StatusOr<vidx::Classification> c = recognizer.Classify(clip);
  if (!c.ok()) {
    std::fprintf(stderr, "%s: %s\n", clip.source.c_str(), c.status().ToString().c_str());
    return;
  }
  if (verbose) {
    std::printf("%-50s %-12s ->", clip.source.c_str(), clip.label.c_str());
    for (const vidx::RankedLabel& r : c->Ranked()) std::printf(" %s %.3f", r.label.c_str(), r.distance);
    std::printf("\n");
  }
  Add(*c, expected, whole);
  const int n = static_cast<int>(clip.frames.size());
  for (int first = 0; first + window <= n; first += step) {
    vidx::LabelledClip w;
    w.label = clip.label;
    w.fps = clip.fps;
    w.source = clip.source;
    w.frames.assign(clip.frames.begin() + first, clip.frames.begin() + first + window);
    w.boxes.assign(clip.boxes.begin() + first, clip.boxes.begin() + first + window);
    vidx::StatusOr<vidx::Classification> cw = recognizer.Classify(w);
    if (cw.ok()) Add(*cw, expected, windows);
  }
}

// Rejection by a threshold on the primary classifier's best distance:
// accepted share of real walk/run/dash vs of other actions.
void PrintRejection(const std::map<std::string, Tally>& whole, const std::map<std::string, Tally>& windows,
                    const std::vector<double>& thresholds) {
  for (const auto* set : {&whole, &windows}) {
    std::vector<double> real, other;
    for (const char* g : {"mocap walk", "mocap run", "mocap dash"}) {
      const auto it = set->find(g);
      if (it != set->end()) real.insert(real.end(), it->second.best.begin(), it->second.best.end());
    }
    const auto it = set->find("mocap other");
    if (it != set->end()) other = it->second.best;
    if (real.empty() || other.empty()) continue;
    std::printf("-- best-distance threshold (%s): real walk/run/dash n %zu, other actions n %zu\n",
                set == &whole ? "whole clips" : "windows", real.size(), other.size());
    for (double q : {0.5, 0.8, 0.9, 0.95, 1.0}) {
      const double t = Quantile(real, q);
      const double kept = std::count_if(other.begin(), other.end(), [&](double d) { return d <= t; });
      std::printf("threshold %.3f: keeps %5.1f%% of real walk/run, %5.1f%% of other actions\n", t, 100 * q,
                  100 * kept / other.size());
    }
    for (double t : thresholds) {
      const double kept_real = std::count_if(real.begin(), real.end(), [&](double d) { return d <= t; });
      const double kept = std::count_if(other.begin(), other.end(), [&](double d) { return d <= t; });
      std::printf("threshold %.3f: keeps %5.1f%% of real walk/run, %5.1f%% of other actions\n", t,
                  100 * kept_real / real.size(), 100 * kept / other.size());
    }
  }
}

// The model: trained in-process from `options`, or read from `path`.
vidx::StatusOr<vidx::ActionModel> LoadModel(bool train, const vidx::DefaultModelOptions& options,
                                            const std::string& path) {
  if (train) return vidx::MakeDefaultModel(options);
  return vidx::ReadActionModelFile(path);
}

// Classifies the held-out procedural clips; false (with a message) when they cannot be rendered.
bool ClassifyProcedural(const vidx::ActionRecognizer& recognizer, const vidx::DefaultModelOptions& heldout,
                        int window_frames, int window_step, std::map<std::string, Tally>* whole,
                        std::map<std::string, Tally>* windows) {
  vidx::StatusOr<std::vector<vidx::LabelledClip>> clips = vidx::RenderProceduralClips(heldout);
  if (!clips.ok()) {
    std::fprintf(stderr, "%s\n", clips.status().ToString().c_str());
    return false;
  }
  for (const vidx::LabelledClip& clip : *clips) {
    ClassifyClip(recognizer, clip, clip.label, window_frames, window_step, &(*whole)["procedural " + clip.label],
                 &(*windows)["procedural " + clip.label]);
  }
  return true;
}

// Classifies rendered mocap clips, grouped as walk / run / dash, other
// actions, the extra labels, and each label on its own.
void ClassifyMocap(const vidx::ActionRecognizer& recognizer, const std::string& mocap_dir,
                   const vidx::MocapDatasetOptions& render, const std::string& extra_labels,
                   const Expectations& expected, double fps, int window_frames, int window_step, bool verbose,
                   std::map<std::string, Tally>* whole, std::map<std::string, Tally>* windows) {
  const vidx::Status status = vidx::ForEachMocapClip(mocap_dir, render, {}, [&](vidx::MocapClip&& rendered) {
    const bool extra = ("," + extra_labels + ",").find("," + rendered.label + ",") != std::string::npos;
    const std::string expect = expected(rendered.label);
    const bool moving = expect == "walk" || expect == "run";
    const std::string group = extra ? "mocap extra" : !moving ? "mocap other" : "mocap " + rendered.label;
    const std::string label = rendered.label;
    vidx::LabelledClip clip = vidx::ToLabelledClip(std::move(rendered));
    clip.fps = fps;
    ClassifyClip(recognizer, clip, moving || extra ? expect : "", window_frames, window_step, &(*whole)[group],
                 &(*windows)[group], verbose);
    ClassifyClip(recognizer, clip, expect, window_frames, window_step, &(*whole)["mocap " + label + " (each)"],
                 &(*windows)["mocap " + label + " (each)"]);
    return true;
  });
  if (!status.ok()) std::fprintf(stderr, "mocap: %s\n", status.ToString().c_str());
}

// The tool's flags with their defaults.
struct Flags {
  std::string model_path = VIDX_DEFAULT_MODEL_PATH, mocap_dir = VIDX_DEFAULT_MOCAP_DIR;
  bool train = false, verbose = false;
  int heldout_performers = 10, heldout_first = 1000, window_frames = 15, window_step = 5;
  uint64_t heldout_seed = 99;
  std::string real_labels = "walk,run,dash";
  // walk-left / walk-right are forward walks turned towards the camera
  // (synth/README.md), so they are walks here: --extra-labels reports them apart.
  std::string other_labels = "bow,wave-right-hand,wave-both-hands,raise-up-both-hands,walk-back,bye,byebye";
  std::string extra_labels = "walk-left,walk-right";
  // The model label each mocap label should get (labels the model does not
  // know are rejection cases: "mocap other").
  std::string expect = "dash=run,walk-left=walk,walk-right=walk,wave-right-hand=wave-one-hand";
  vidx::DefaultModelOptions options;
  std::vector<double> thresholds = {2.2, 2.25, 2.3, 2.35, 2.4};
  // How the mocap is rendered (side view by default; e.g. --mocap.render.view_azimuth_offset_deg 45
  // --mocap.render.view_elevation_deg 25 --mocap.render.fit_height_to_path 1 for an oblique, elevated camera).
  vidx::MocapDatasetOptions render;
  double mocap_capture_fps = 0;
};

void AddFlags(CLI::App& app, Flags& f) {
  app.add_option("--mocap-capture-fps", f.mocap_capture_fps,
                 "sample the mocap at this rate and play it at the model's (slow-capture footage); 0 = the model's");
  app.add_option("--thresholds", f.thresholds, "best distances at which to report the accepted shares");
  app.add_option("--model", f.model_path, "model file to measure");
  app.add_flag("--verbose", f.verbose, "print every mocap clip's ranking");
  app.add_flag("--train", f.train, "train the model in-process from the DefaultModelOptions flags instead");
  app.add_option("--mocap", f.mocap_dir, "mocap-bandai folder ('' = skip the real-motion part)");
  app.add_option("--heldout-performers", f.heldout_performers, "held-out procedural performers per label");
  app.add_option("--heldout-first", f.heldout_first, "first held-out performer id");
  app.add_option("--heldout-seed", f.heldout_seed, "appearance seed of the held-out clips");
  app.add_option("--real-labels", f.real_labels, "mocap labels that should be walk / run (dash counts as run)");
  app.add_option("--other-labels", f.other_labels, "mocap labels of other actions (rejection statistics)");
  app.add_option("--extra-labels", f.extra_labels, "mocap labels reported on their own only");
  app.add_option("--expect", f.expect, "FROM=TO pairs: mocap label FROM should get the model's label TO");
  app.add_option("--window-frames", f.window_frames, "frames of a short window (1.5 s at 10 fps)");
  app.add_option("--window-step", f.window_step, "frames between window starts");
  vidx::ForEachOption(f.options, [&](const std::string& name, auto& field, const char* doc) {
    app.add_option("--" + name, field, doc);
  });
  vidx::ForEachOption(
      f.render.render,
      [&](const std::string& name, auto& field, const char* doc) { app.add_option("--" + name, field, doc); },
      "mocap.render.");
  vidx::ForEachOption(
      f.render.appearance,
      [&](const std::string& name, auto& field, const char* doc) { app.add_option("--" + name, field, doc); },
      "mocap.appearance.");
  app.add_option("--mocap.seed", f.render.seed, "appearance seed of the mocap renderings");
}

// Accuracy of whole clips and of windows per group, then the rejection statistics.
void PrintReport(const Flags& f, const vidx::ActionModel& model, double fps, const std::map<std::string, Tally>& whole,
                 const std::map<std::string, Tally>& windows) {
  std::printf("primary classifier: %s\n", vidx::NameOf(model.options.classifier.method));
  std::printf("-- whole clips (%.0f s at %.0f fps)\n", f.options.clips.max_seconds, fps);
  for (const auto& [name, t] : whole) Print(name, t, t.scored);
  std::printf("-- windows of %d frames every %d\n", f.window_frames, f.window_step);
  for (const auto& [name, t] : windows) Print(name, t, t.scored);
  PrintRejection(whole, windows, f.thresholds);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Measure vidx's default action model on held-out procedural and rendered mocap clips"};
  Flags f;
  AddFlags(app, f);
  CLI11_PARSE(app, argc, argv);

  const auto start = std::chrono::steady_clock::now();
  if (!f.train && !std::ifstream(f.model_path, std::ios::binary)) {
    std::fprintf(stderr, "cannot open %s\n", f.model_path.c_str());
    return 1;
  }
  const vidx::StatusOr<vidx::ActionModel> model = LoadModel(f.train, f.options, f.model_path);
  if (!model.ok()) {
    std::fprintf(stderr, "%s\n", model.status().ToString().c_str());
    return 1;
  }
  std::printf("model: %zu references, %d eigenvectors, fps %.1f (%.1f s)\n", model->references.size(),
              model->num_eigenvectors(), model->options.fps,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  const vidx::ActionRecognizer recognizer(*model);
  const double fps = model->options.fps > 0 ? model->options.fps : f.options.clips.fps;

  std::map<std::string, Tally> whole, windows;
  // (1) Held-out procedural clips.
  vidx::DefaultModelOptions heldout = f.options;
  heldout.first_performer = f.heldout_first;
  heldout.performers = f.heldout_performers;
  heldout.gesture_performers = f.heldout_performers;
  heldout.takes = 1;
  heldout.clips.seed = f.heldout_seed;
  heldout.clips.fps = fps;
  if (!ClassifyProcedural(recognizer, heldout, f.window_frames, f.window_step, &whole, &windows)) return 1;
  // (2) Rendered mocap (side view for travelling takes, front for in-place ones).
  if (!f.mocap_dir.empty()) {
    f.render.fps = f.mocap_capture_fps > 0 ? f.mocap_capture_fps : fps;
    f.render.labels = f.real_labels + "," + f.other_labels + (f.extra_labels.empty() ? "" : "," + f.extra_labels);
    f.render.procedural_performers = 0;
    Expectations expected;
    expected.model_labels = model->labels;
    std::stringstream pairs(f.expect);
    for (std::string pair; std::getline(pairs, pair, ',');) {
      const size_t eq = pair.find('=');
      if (eq != std::string::npos) expected.map[pair.substr(0, eq)] = pair.substr(eq + 1);
    }
    ClassifyMocap(recognizer, f.mocap_dir, f.render, f.extra_labels, expected, fps, f.window_frames, f.window_step,
                  f.verbose, &whole, &windows);
  }
  PrintReport(f, *model, fps, whole, windows);
  std::printf("total %.1f s\n", std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  return 0;
}
