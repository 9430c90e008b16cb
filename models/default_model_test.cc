// The default action model as built by the vidx_default_model target
// (VIDX_DEFAULT_MODEL_PATH): it parses, knows walk and run at 10 fps, and
// classifies held-out procedural clips and, where mocap-bandai is present,
// renderings of real walk and run motion capture.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "models/default_model.h"
#include "recognizer/recognizer.h"

namespace vidx {
namespace {

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

ActionModel LoadDefaultModel() {
  StatusOr<ActionModel> model = ParseActionModel(ReadAll(VIDX_DEFAULT_MODEL_PATH));
  VIDX_CHECK(model.ok()) << VIDX_DEFAULT_MODEL_PATH << ": " << model.status().ToString();
  return *std::move(model);
}

// Fraction of `clips` whose primary label is their own (dash counts as run),
// over whole clips and over 15-frame (1.5 s at 10 fps) windows every 5 frames.
struct Rates {
  double whole = 0, windows = 0;
  int clips = 0, window_count = 0;
};
void Tally(const ActionRecognizer& recognizer, const LabelledClip& clip, Rates* r, int* whole_ok, int* windows_ok) {
  const std::string expected = clip.label == "dash" ? "run" : clip.label;
  StatusOr<Classification> c = recognizer.Classify(clip);
  ASSERT_TRUE(c.ok()) << clip.source << ": " << c.status().ToString();
  ++r->clips;
  *whole_ok += c->BestLabel() == expected;
  constexpr int kWindow = 15, kStep = 5;
  for (size_t first = 0; first + kWindow <= clip.frames.size(); first += kStep) {
    LabelledClip w;
    w.fps = clip.fps;
    w.source = clip.source;
    w.frames.assign(clip.frames.begin() + first, clip.frames.begin() + first + kWindow);
    w.boxes.assign(clip.boxes.begin() + first, clip.boxes.begin() + first + kWindow);
    StatusOr<Classification> cw = recognizer.Classify(w);
    ASSERT_TRUE(cw.ok()) << clip.source << " window at " << first << ": " << cw.status().ToString();
    ++r->window_count;
    *windows_ok += cw->BestLabel() == expected;
  }
}

TEST(DefaultModelTest, ParsesWithWalkAndRunAtTenFps) {
  const ActionModel model = LoadDefaultModel();
  EXPECT_EQ(model.labels, (std::vector<std::string>{"run", "walk"}));
  EXPECT_DOUBLE_EQ(model.options.fps, 10.0);
  const DefaultModelOptions defaults;
  EXPECT_EQ(model.references.size(), static_cast<size_t>(2 * defaults.performers * defaults.takes));
  EXPECT_EQ(model.num_eigenvectors(), defaults.recognizer.eigenspace.eigenvectors);

  const std::string provenance_path =
      (std::filesystem::path(VIDX_DEFAULT_MODEL_PATH).parent_path() / "default.provenance.json").string();
  const nlohmann::json provenance = nlohmann::json::parse(ReadAll(provenance_path), nullptr, /*allow_exceptions=*/false);
  ASSERT_FALSE(provenance.is_discarded()) << provenance_path << " is not JSON";
  EXPECT_EQ(provenance["generator"], "vidx_make_default_model");
  EXPECT_EQ(provenance["labels"], nlohmann::json({"run", "walk"}));
  EXPECT_EQ(provenance["fps"], 10.0);
  EXPECT_EQ(provenance["performers"], defaults.performers);
}

// The build is deterministic: the same options give the same bytes.
TEST(DefaultModelTest, IsDeterministicFromItsSeed) {
  DefaultModelOptions options;
  options.performers = 2;
  options.takes = 1;
  const StatusOr<ActionModel> a = MakeDefaultModel(options), b = MakeDefaultModel(options);
  ASSERT_TRUE(a.ok() && b.ok()) << a.status().ToString() << " " << b.status().ToString();
  EXPECT_EQ(SerializeActionModel(*a), SerializeActionModel(*b));
  options.clips.seed += 1;
  const StatusOr<ActionModel> c = MakeDefaultModel(options);
  ASSERT_TRUE(c.ok()) << c.status().ToString();
  EXPECT_NE(SerializeActionModel(*a), SerializeActionModel(*c));
}

TEST(DefaultModelTest, ClassifiesHeldOutProceduralPerformers) {
  const ActionRecognizer recognizer(LoadDefaultModel());
  DefaultModelOptions heldout;
  heldout.first_performer = 1000;  // Training uses 0 .. performers - 1.
  heldout.performers = 8;
  heldout.takes = 1;
  heldout.clips.seed = 99;         // Other appearances than training.
  StatusOr<std::vector<LabelledClip>> clips = RenderProceduralClips(heldout);
  ASSERT_TRUE(clips.ok()) << clips.status().ToString();
  Rates r;
  int whole_ok = 0, windows_ok = 0;
  for (const LabelledClip& clip : *clips) Tally(recognizer, clip, &r, &whole_ok, &windows_ok);
  ASSERT_EQ(r.clips, 16);
  // Measured (2026-12-14): 100% of whole clips, 100% of windows.
  EXPECT_GE(whole_ok, 15) << "of " << r.clips;
  EXPECT_GE(static_cast<double>(windows_ok) / r.window_count, 0.95) << windows_ok << " of " << r.window_count;
}

// The honest check: renderings of real human walk and run motion capture
// (mocap-bandai, side view, 10 fps), which the model never saw; and
// renderings of real gestures in place (not walk or run), whose best
// distances must lie above those of the walks and runs (the indexer's
// rejection threshold relies on it).
TEST(DefaultModelTest, ClassifiesRenderedRealWalkAndRunMotion) {
  const std::string dir = std::string(VIDX_SHARED_DATA_DIR) + "/mocap-bandai";
  if (!std::filesystem::exists(dir + "/index.csv")) GTEST_SKIP() << dir << "/index.csv is absent";
  const ActionRecognizer recognizer(LoadDefaultModel());
  MocapDatasetOptions render;
  render.labels = "walk,run,wave-right-hand,bow,raise-up-both-hands";
  render.fps = 10;
  render.procedural_performers = 0;
  Rates walk, run;
  int walk_ok = 0, walk_windows_ok = 0, run_ok = 0, run_windows_ok = 0;
  std::vector<double> moving_best, gesture_best;
  const Status status = ForEachMocapClip(dir, render, {}, [&](MocapClip&& rendered) {
    const LabelledClip clip = ToLabelledClip(std::move(rendered));
    if (clip.label == "walk" || clip.label == "run") {
      if (clip.label == "walk") {
        Tally(recognizer, clip, &walk, &walk_ok, &walk_windows_ok);
      } else {
        Tally(recognizer, clip, &run, &run_ok, &run_windows_ok);
      }
    }
    StatusOr<Classification> c = recognizer.Classify(clip);
    EXPECT_TRUE(c.ok()) << clip.source << ": " << c.status().ToString();
    if (c.ok()) (clip.label == "walk" || clip.label == "run" ? moving_best : gesture_best).push_back(c->Ranked().front().distance);
    return true;
  });
  ASSERT_TRUE(status.ok()) << status.ToString();
  ASSERT_EQ(walk.clips, 51);
  ASSERT_EQ(run.clips, 36);
  ASSERT_EQ(gesture_best.size(), 57u);
  // Measured (2026-12-14, MDA with aligned centroids): walk 50/51 clips
  // (98%), 97.5% of 1.5-s windows; run 30/36 (83%), 78.6% of windows.
  EXPECT_GE(walk_ok, 47);
  EXPECT_GE(static_cast<double>(walk_windows_ok) / walk.window_count, 0.92);
  EXPECT_GE(run_ok, 27);
  EXPECT_GE(static_cast<double>(run_windows_ok) / run.window_count, 0.72);
  // Rejection: the 80th percentile of the walks' and runs' best distances
  // (measured 2.13) is below every gesture's (measured min 2.26).
  std::sort(moving_best.begin(), moving_best.end());
  const double p80 = moving_best[moving_best.size() * 8 / 10];
  const double above = std::count_if(gesture_best.begin(), gesture_best.end(), [&](double d) { return d > p80; });
  EXPECT_GE(above / gesture_best.size(), 0.9) << "80th percentile of walk/run " << p80;
}

}  // namespace
}  // namespace vidx
