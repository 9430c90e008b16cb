// The default action model as built by the vidx_default_model target
// (VIDX_DEFAULT_MODEL_PATH): it parses, knows walk and run at 10 fps, and
// classifies held-out procedural clips and, where mocap-bandai is present,
// renderings of real walk and run motion capture.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <tuple>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "models/default_model.h"
#include "recognizer/evaluation.h"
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

// Correct primary labels (dash counts as run) over whole clips and over
// 15-frame (1.5 s at 10 fps) windows every 5 frames, and the whole clips'
// best distances.
struct Counts {
  int clips = 0, clips_ok = 0, windows = 0, windows_ok = 0;
  std::vector<double> best;
  double window_rate() const { return windows > 0 ? static_cast<double>(windows_ok) / windows : 0; }
};
void Tally(const ActionRecognizer& recognizer, const LabelledClip& clip, Counts* counts) {
  const std::string expected = clip.label == "dash" ? "run" : clip.label;
  StatusOr<Classification> c = recognizer.Classify(clip);
  ASSERT_TRUE(c.ok()) << clip.source << ": " << c.status().ToString();
  ++counts->clips;
  counts->clips_ok += c->BestLabel() == expected;
  counts->best.push_back(c->Ranked().front().distance);
  constexpr int kWindow = 15, kStep = 5;
  for (size_t first = 0; first + kWindow <= clip.frames.size(); first += kStep) {
    LabelledClip w;
    w.fps = clip.fps;
    w.source = clip.source;
    w.frames.assign(clip.frames.begin() + first, clip.frames.begin() + first + kWindow);
    w.boxes.assign(clip.boxes.begin() + first, clip.boxes.begin() + first + kWindow);
    StatusOr<Classification> cw = recognizer.Classify(w);
    ASSERT_TRUE(cw.ok()) << clip.source << " window at " << first << ": " << cw.status().ToString();
    ++counts->windows;
    counts->windows_ok += cw->BestLabel() == expected;
  }
}

TEST(DefaultModelTest, ParsesWithWalkAndRunAtTenFps) {
  const ActionModel model = LoadDefaultModel();
  EXPECT_EQ(model.labels, (std::vector<std::string>{"run", "walk"}));
  EXPECT_DOUBLE_EQ(model.options.fps, 10.0);
  const DefaultModelOptions defaults;
  EXPECT_EQ(model.references.size(),
            static_cast<size_t>(2 * defaults.performers * defaults.takes * defaults.renderings_per_take));
  EXPECT_EQ(model.num_eigenvectors(), defaults.recognizer.eigenspace.eigenvectors);

  const std::string provenance_path =
      (std::filesystem::path(VIDX_DEFAULT_MODEL_PATH).parent_path() / "default.provenance.json").string();
  const nlohmann::json provenance =
      nlohmann::json::parse(ReadAll(provenance_path), nullptr, /*allow_exceptions=*/false);
  ASSERT_FALSE(provenance.is_discarded()) << provenance_path << " is not JSON";
  EXPECT_EQ(provenance["generator"], "vidx_make_default_model");
  EXPECT_EQ(provenance["labels"], nlohmann::json({"run", "walk"}));
  EXPECT_EQ(provenance["fps"], 10.0);
  EXPECT_EQ(provenance["performers"], defaults.performers);
  EXPECT_EQ(provenance["view_azimuths_deg"], defaults.view_azimuths_deg);
  EXPECT_EQ(provenance["capture_fps"], defaults.capture_fps);
}

// Every label sees every camera and capture rate equally often.
TEST(DefaultModelTest, ListsEveryCameraAndRateForEachLabel) {
  DefaultModelOptions options;
  options.performers = 7;
  options.takes = 1;
  options.renderings_per_take = 6;  // 7 x 6 = 42 clips = 7 azimuths x 3 elevations x 2 rates.
  const StatusOr<std::vector<ProceduralClipSpec>> specs = ListProceduralClips(options);
  ASSERT_TRUE(specs.ok()) << specs.status().ToString();
  ASSERT_EQ(specs->size(), 84u);
  std::map<std::tuple<std::string, double, double, double>, int> seen;
  for (const ProceduralClipSpec& s : *specs) ++seen[{s.action, s.azimuth_deg, s.elevation_deg, s.capture_fps}];
  EXPECT_EQ(seen.size(), 84u);
  EXPECT_EQ(seen.count({"run", -90.0, 30.0, 7.0}), 1u);

  options.view_azimuths_deg = "0,abc";
  EXPECT_NE(options.Validate().message().find("view_azimuths_deg"), std::string::npos);
  options.view_azimuths_deg = "0";
  options.capture_fps = "12";  // Faster than clips.fps (10).
  EXPECT_NE(options.Validate().message().find("capture_fps"), std::string::npos);
}

// A walk straight towards an elevated camera moves down the frame; the
// default clips' frames grow so that the whole path stays in view.
TEST(DefaultModelTest, ElevatedViewOfTravelInDepthStaysInTheFrame) {
  DefaultModelOptions options;
  ProceduralClipSpec spec;
  spec.action = "walk";
  spec.azimuth_deg = 90;
  spec.elevation_deg = 30;
  spec.capture_fps = 10;
  const StatusOr<LabelledClip> fitted = RenderProceduralClip(options, spec);
  ASSERT_TRUE(fitted.ok()) << fitted.status().ToString();
  ASSERT_GE(fitted->frames.size(), 30u);  // 3 s at 10 fps.
  const int rows = fitted->frames[0].rows;
  EXPECT_GT(rows, options.clips.render.image_height_px + 40);  // About 1.2 m/s x 3 s x sin 30 deg x 0.47 px/cm.
  for (const BoxPx& box : fitted->boxes) {
    ASSERT_GT(box.h, 60);  // The whole 80-px figure (x cos 30 deg) in view.
    EXPECT_GT(box.y, 0);
    EXPECT_LT(box.Bottom(), rows - 0.5 * options.clips.render.ground_margin_px);
  }
  options.clips.render.fit_height_to_path = false;
  const StatusOr<LabelledClip> fixed = RenderProceduralClip(options, spec);
  ASSERT_TRUE(fixed.ok()) << fixed.status().ToString();
  EXPECT_EQ(fixed->frames[0].rows, options.clips.render.image_height_px);
  const auto cut = std::count_if(fixed->boxes.begin(), fixed->boxes.end(), [&](const BoxPx& b) {
    return b.h < 60 || b.Bottom() >= options.clips.render.image_height_px - 0.5;
  });
  EXPECT_GT(cut, 5) << "without fitting, the near part of the path should leave the frame";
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

// Gesture labels: their own performer and rendering counts, every second
// clip with the stable, person-centred box (fixed, standing height), and a
// deterministic model that knows them.
TEST(DefaultModelTest, GestureLabelsHaveTheirOwnCountsAndStableBoxes) {
  DefaultModelOptions options;
  options.labels = "walk,wave-one-hand,bow";
  options.performers = 3;
  options.gesture_performers = 2;
  options.takes = 1;
  options.renderings_per_take = 2;
  options.gesture_renderings_per_take = 2;
  options.gesture_stable_box_share = 0.5;
  const StatusOr<std::vector<ProceduralClipSpec>> specs = ListProceduralClips(options);
  ASSERT_TRUE(specs.ok()) << specs.status().ToString();
  ASSERT_EQ(specs->size(), 3u * 2 + 2 * 2 + 2 * 2);
  int stable = 0;
  for (const ProceduralClipSpec& s : *specs) {
    if (s.action == "walk") {
      EXPECT_FALSE(s.stable_box);
    }
    stable += s.stable_box ? 1 : 0;
  }
  EXPECT_EQ(stable, 4);  // Half of each gesture label's 4 clips.
  for (const ProceduralClipSpec& s : *specs) {
    if (s.action != "wave-one-hand") continue;
    const StatusOr<LabelledClip> clip = RenderProceduralClip(options, s);
    ASSERT_TRUE(clip.ok()) << clip.status().ToString();
    EXPECT_EQ(clip->label, "wave-one-hand");
    double lo = 1e9, hi = 0;
    for (const BoxPx& b : clip->boxes) lo = std::min(lo, b.h), hi = std::max(hi, b.h);
    if (s.stable_box) {
      EXPECT_EQ(lo, hi) << "a stable box does not change";
      EXPECT_NEAR(lo, options.clips.render.figure_height_px, 0.15 * options.clips.render.figure_height_px);
    } else {
      EXPECT_GT(hi, lo + 1) << "the limbs' box follows the waving hand";
    }
  }
  options.labels = "walk,moonwalk";
  EXPECT_NE(options.Validate().message().find("moonwalk"), std::string::npos);
  options.labels = "bow,bow";
  EXPECT_NE(options.Validate().message().find("twice"), std::string::npos);

  options.labels = "walk,wave-both-hands,jump";
  options.performers = 2;
  options.gesture_performers = 2;
  const StatusOr<ActionModel> a = MakeDefaultModel(options), b = MakeDefaultModel(options);
  ASSERT_TRUE(a.ok() && b.ok()) << a.status().ToString() << " " << b.status().ToString();
  EXPECT_EQ(a->labels, (std::vector<std::string>{"jump", "walk", "wave-both-hands"}));
  EXPECT_EQ(SerializeActionModel(*a), SerializeActionModel(*b));
}

// ScoreModel: clips of a data-set label count as right when the model gives
// the label the expectation maps it to; labels the model does not know are
// expected as "" and never right.
TEST(DefaultModelTest, ScoreModelCountsMappedLabels) {
  const ActionModel model = LoadDefaultModel();
  DefaultModelOptions heldout;
  heldout.first_performer = 2000;
  heldout.performers = 2;
  heldout.takes = 1;
  heldout.renderings_per_take = 1;
  heldout.view_azimuths_deg = "0";
  heldout.view_elevations_deg = "0";
  heldout.capture_fps = "10";
  heldout.clips.seed = 7;
  StatusOr<std::vector<LabelledClip>> clips = RenderProceduralClips(heldout);
  ASSERT_TRUE(clips.ok()) << clips.status().ToString();
  for (LabelledClip& clip : *clips) clip.label = clip.label == "walk" ? "gait-walk" : "hop";
  ModelScoreOptions options;
  options.expect = "gait-walk=walk";
  const StatusOr<ModelScoreReport> report = ScoreModel(model, *clips, options);
  ASSERT_TRUE(report.ok()) << report.status().ToString();
  ASSERT_EQ(report->labels.size(), 2u);
  EXPECT_EQ(report->labels[0].label, "gait-walk");
  EXPECT_EQ(report->labels[0].expected, "walk");
  EXPECT_EQ(report->labels[0].clips, 2);
  EXPECT_EQ(report->labels[0].clips_correct, 2);  // Side-view walks at 10 fps.
  EXPECT_GE(report->labels[0].windows, 2 * 4);    // 3 s: windows of 1.5 s every 0.5 s.
  EXPECT_EQ(report->labels[1].expected, "");      // "hop" is not in the model.
  EXPECT_EQ(report->labels[1].clips_correct, 0);
  options.expect = "walk";
  EXPECT_FALSE(ScoreModel(model, *clips, options).ok());
  options.expect = "";
  options.classifier = "knn";
  EXPECT_FALSE(ScoreModel(model, *clips, options).ok());
}

TEST(DefaultModelTest, ClassifiesHeldOutProceduralPerformers) {
  const ActionRecognizer recognizer(LoadDefaultModel());
  DefaultModelOptions heldout;
  heldout.first_performer = 1000;  // Training uses 0 .. performers - 1.
  heldout.performers = 7;
  heldout.takes = 1;        // 7 x 6 renderings: every camera and rate once per label.
  heldout.clips.seed = 99;  // Other appearances than training.
  StatusOr<std::vector<LabelledClip>> clips = RenderProceduralClips(heldout);
  ASSERT_TRUE(clips.ok()) << clips.status().ToString();
  Counts counts;
  for (const LabelledClip& clip : *clips) Tally(recognizer, clip, &counts);
  ASSERT_EQ(counts.clips, 84);
  // MDA (its class averages blur the 42 views) gets 75 of 84 clips (89%)
  // and 224 of 252 windows (89%).
  EXPECT_GE(counts.clips_ok, 72);
  EXPECT_GE(counts.window_rate(), 0.86) << counts.windows_ok << " of " << counts.windows;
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
  Counts walk, run, gestures;
  const Status status = ForEachMocapClip(dir, render, {}, [&](MocapClip&& rendered) {
    const LabelledClip clip = ToLabelledClip(std::move(rendered));
    Tally(recognizer, clip, clip.label == "walk" ? &walk : clip.label == "run" ? &run : &gestures);
    return true;
  });
  ASSERT_TRUE(status.ok()) << status.ToString();
  ASSERT_EQ(walk.clips, 51);
  ASSERT_EQ(run.clips, 36);
  ASSERT_EQ(gestures.clips, 57);
  // MDA with aligned centroids: walk 46/51 clips (90%), 90.5% of 1.5-s
  // windows; run 30/36 (83%), 78.6% of windows.
  EXPECT_GE(walk.clips_ok, 44);
  EXPECT_GE(walk.window_rate(), 0.87);
  EXPECT_GE(run.clips_ok, 29);
  EXPECT_GE(run.window_rate(), 0.75);
  // Rejection: the 80th percentile of the walks' and runs' best distances
  // (measured about 2.1) is below every gesture's (measured min 2.22).
  std::vector<double> moving = walk.best;
  moving.insert(moving.end(), run.best.begin(), run.best.end());
  std::sort(moving.begin(), moving.end());
  const double p80 = moving[moving.size() * 8 / 10];
  const double above = std::count_if(gestures.best.begin(), gestures.best.end(), [&](double d) { return d > p80; });
  EXPECT_GE(above / gestures.best.size(), 0.9) << "80th percentile of walk/run " << p80;
}

}  // namespace
}  // namespace vidx
