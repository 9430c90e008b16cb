#include "recognizer/track_segmenter.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "recognizer/normalization.h"
#include "recognizer/recognizer.h"

namespace vidx {
namespace {

// A stick figure 40 px tall. kMarch travels (1.5 px/frame) swinging its legs
// with one arm pointing forward; kWave waves an arm in place; kStill stands.
enum class Motion { kMarch, kWave, kStill };

struct Scene {
  std::vector<cv::Mat> frames;
  std::vector<BoxPx> boxes;
};

// Draws `frames` frames of `motion` starting at centre x `x0`, appending to
// `scene`; returns the centre x after the last frame.
double Draw(Motion motion, int direction, int frames, double x0, unsigned seed, Scene* scene) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(0.85, 1.15);
  const double speed = 1.5 * jitter(rng), period = 12 * jitter(rng);
  const int body_gray = static_cast<int>(50 * jitter(rng));
  cv::RNG noise(seed);
  const double bottom = 55;
  double cx = x0;
  for (int i = 0; i < frames; ++i) {
    cv::Mat frame(64, 160, CV_8UC1);
    noise.fill(frame, cv::RNG::NORMAL, 150, 3);
    if (motion == Motion::kMarch) cx += direction * speed;
    const double phase = 2 * M_PI * i / period;
    auto p = [&](double dx, double dy) {
      return cv::Point(static_cast<int>(std::lround(cx + dx)), static_cast<int>(std::lround(bottom - dy)));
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
      cv::line(frame, p(0, 18), p(-4, 0), color, 3);
      cv::line(frame, p(0, 18), p(4, 0), color, 3);
    }
    scene->frames.push_back(frame);
    scene->boxes.push_back(BoxPx{cx - 10, bottom - 40, 20, 40});
  }
  return cx;
}

LabelledClip Clip(const std::string& label, Motion motion, int direction, unsigned seed) {
  Scene scene;
  Draw(motion, direction, 36, direction > 0 ? 30 : direction < 0 ? 130 : 80, seed, &scene);
  LabelledClip clip;
  clip.label = label;
  clip.group = "g" + std::to_string(seed % 3);
  clip.source = label + "#" + std::to_string(seed);
  clip.frames = scene.frames;
  clip.boxes = scene.boxes;
  return clip;
}

ActionModel TrainModel(const std::string& method, const std::string& directional = "",
                       const std::string& channels = "motion", int mad_nearest = 0) {
  std::vector<LabelledClip> clips;
  for (unsigned seed = 1; seed <= 6; ++seed) {
    clips.push_back(Clip("march", Motion::kMarch, seed % 2 ? 1 : -1, seed));
    clips.push_back(Clip("wave", Motion::kWave, 0, 100 + seed));
  }
  RecognizerOptions options;
  options.eigenspace.eigenvectors = 10;
  EXPECT_TRUE(EnumFromName(method, &options.classifier.method)) << method;
  options.classifier.mad_nearest = mad_nearest;
  options.direction.directional_labels = directional;
  EXPECT_TRUE(EnumFromName(channels, &options.feature.channels)) << channels;
  options.feature.flow_height_px = 40;
  auto model = Train(clips, options);
  EXPECT_TRUE(model.ok()) << model.status().ToString();
  return *model;
}

// The incremental window distances equal ActionRecognizer's on the same
// feature images, for every classifier, with mirroring, with and without flow
// channels (whose mirroring also swaps the +x and -x channels), and for MAD
// over the 2 nearest references ("mad2"), whether a frame is projected in
// both orientations or only in those its window needs.
TEST(WindowClassifierTest, MatchesActionRecognizer) {
  for (const std::string channels : {"motion", "motion+flow"}) {
    for (const std::string method : {"md", "mad", "mda", "mad2"}) {
      for (const std::string directional : {"", "march"}) {
        const ActionModel model =
            method == "mad2" ? TrainModel("mad", directional, channels, 2) : TrainModel(method, directional, channels);
        ASSERT_EQ(model.eigenspace.mean.size(), model.options.FeatureDimension());
        const ActionRecognizer recognizer(model);
        const WindowClassifier windows(model);
        for (int direction : {1, -1, 0}) {
          const LabelledClip clip =
              Clip("x", direction == 0 ? Motion::kWave : Motion::kMarch, direction, 77 + direction);
          auto features = ExtractActionFeatures(clip, model.options);
          ASSERT_TRUE(features.ok());
          const Classification expected = recognizer.ClassifyFeatures(*features);
          const Eigen::MatrixXf raw = features->Unmirrored(model.options.normalization);
          std::vector<WindowClassifier::FrameProjection> projections;
          // Any common scale of the raw images is removed by the magnitude
          // normalisation. Odd frames are projected lazily, in the orientations
          // the window needs only (as TrackSegmenter does).
          const int needed = windows.OrientationsFor(features->mirrored);
          EXPECT_EQ(needed, !features->mirrored ? 1 : directional.empty() ? 2 : 3);
          for (Eigen::Index t = 0; t < raw.cols(); ++t) {
            const Eigen::VectorXf x = 3.0f * raw.col(t);
            if (t % 2 == 0) {
              projections.push_back(windows.ProjectFrame(x));
              continue;
            }
            projections.push_back(windows.Measure(x));
            for (int o = 0; o < 2; ++o) {
              if (needed & (1 << o)) windows.Project(x, o, &projections.back());
            }
            EXPECT_EQ(projections.back().projected[1], (needed & 2) != 0);
          }
          std::vector<const WindowClassifier::FrameProjection*> frames;
          for (const auto& p : projections) frames.push_back(&p);
          const std::vector<RankedLabel> ranked = windows.Rank(frames, features->mirrored);
          const std::vector<RankedLabel>& want = expected.Ranked();
          ASSERT_EQ(ranked.size(), want.size());
          for (size_t i = 0; i < want.size(); ++i) {
            EXPECT_EQ(ranked[i].label, want[i].label)
                << channels << " " << method << " " << directional << " " << direction;
            EXPECT_NEAR(ranked[i].distance, want[i].distance, 2e-4) << channels << " " << method << " " << i;
          }
        }
      }
    }
  }
}

Track TrackOf(const Scene& scene, double fps, int64_t id) {
  Track track;
  track.local_id = id;
  track.kind = kTrackKindPedestrian;
  for (size_t i = 0; i < scene.frames.size(); ++i) {
    TrackPoint p;
    p.frame_index = static_cast<int64_t>(i);
    p.timestamp_ms = 1000.0 * i / fps;
    p.box = scene.boxes[i];
    track.points.push_back(p);
  }
  return track;
}

// 80 frames of a march to the right, then 70 of standing still there.
Scene MarchThenStill() {
  Scene scene;
  const double x = Draw(Motion::kMarch, 1, 80, 15, 5, &scene);
  Draw(Motion::kStill, 0, 70, x, 6, &scene);
  return scene;
}

// The windows of track `id` after running one segmenter over `scene`.
std::vector<WindowResult> WindowsOf(const WindowClassifier& classifier, const SegmenterOptions& options,
                                    const std::vector<Track>& tracks, const Scene& scene, double fps, int64_t id) {
  TrackSegmenter segmenter(classifier, options, tracks, fps);
  for (size_t i = 0; i < scene.frames.size(); ++i) segmenter.AddFrame(scene.frames[i], static_cast<int64_t>(i));
  segmenter.Finish();
  return segmenter.windows().at(id);
}

// A person marches for 3.2 s, then stands still for 2.8 s: the segmenter
// finds march then standing, with the boundary near the change.
TEST(TrackSegmenterTest, MarchThenStand) {
  const ActionModel model = TrainModel("mda");
  const WindowClassifier classifier(model);
  const Scene scene = MarchThenStill();
  const double fps = 25;  // As the training clips.
  const Track track = TrackOf(scene, fps, 3);
  SegmenterOptions options;
  options.reject_distance = 4;  // This test is about the segmentation, not rejection.
  std::vector<Track> tracks = {track};
  TrackSegmenter segmenter(classifier, options, tracks, fps);
  EXPECT_EQ(segmenter.frame_step(), 1);  // The model's fps is unknown (0): every frame.
  for (size_t i = 0; i < scene.frames.size(); ++i) segmenter.AddFrame(scene.frames[i], static_cast<int64_t>(i));
  const std::vector<ActionSegment> segments = segmenter.Finish();
  ASSERT_EQ(segments.size(), 2u);
  EXPECT_EQ(segments[0].label, "march");
  EXPECT_EQ(segments[1].label, kStandingLabel);
  EXPECT_EQ(segments[0].start_frame, 0);
  EXPECT_EQ(segments[1].end_frame, 149);
  // The change is at frame 80; windows of 1.5 s (38 frames) blur it by less than a window.
  EXPECT_NEAR(static_cast<double>(segments[1].start_frame), 80.0, 38.0);
  EXPECT_GT(segments[0].score, 0.0);
  const auto& windows = segmenter.windows().at(3);
  EXPECT_GE(windows.size(), 20u);
  EXPECT_GT(windows.front().speed_h_s, 0.3);
  EXPECT_LT(windows.back().speed_h_s, 0.01);

  // The same march at a third of the speed (an 8.3 fps clock): slower than half
  // of every march training sample, so the kinematic gate rules march out.
  EXPECT_GT(classifier.SlowSpeed("march"), 0.5);
  EXPECT_NEAR(classifier.SlowSpeed("wave"), 0.0, 0.1);
  for (TrackPoint& p : tracks[0].points) p.timestamp_ms *= 3;
  TrackSegmenter slow(classifier, options, tracks, fps / 3);
  for (size_t i = 0; i < scene.frames.size(); ++i) slow.AddFrame(scene.frames[i], static_cast<int64_t>(i));
  const std::vector<ActionSegment> gated = slow.Finish();
  ASSERT_FALSE(gated.empty());
  for (const ActionSegment& s : gated) EXPECT_NE(s.label, "march");
}

// Windows and segments of `tracks` over `scene` when the tracks arrive while
// they grow, one frame's points at a time, as a tracker gives them; each frame
// waits until ReadyFor() says so (or is fed at once with `wait` false).
std::pair<std::map<int64_t, std::vector<WindowResult>>, std::vector<ActionSegment>> Online(
    const WindowClassifier& classifier, const SegmenterOptions& options, const std::vector<Track>& tracks,
    const Scene& scene, double fps, bool wait) {
  TrackSegmenter segmenter(classifier, options, fps);
  std::vector<int64_t> waiting;
  for (size_t i = 0; i < scene.frames.size(); ++i) {
    const int64_t frame = static_cast<int64_t>(i);
    for (const Track& t : tracks) {
      if (frame < t.FirstFrame() || frame > t.LastFrame()) continue;
      segmenter.AddTrackPoints(t.local_id, {t.points[static_cast<size_t>(frame - t.FirstFrame())]},
                               frame == t.LastFrame());
    }
    waiting.push_back(frame);
    while (!waiting.empty() && (!wait || segmenter.ReadyFor(waiting.front()))) {
      segmenter.AddFrame(scene.frames[static_cast<size_t>(waiting.front())], waiting.front());
      waiting.erase(waiting.begin());
    }
  }
  for (int64_t frame : waiting) segmenter.AddFrame(scene.frames[static_cast<size_t>(frame)], frame);
  std::vector<ActionSegment> segments = segmenter.Finish();
  return {segmenter.windows(), segments};
}

// Tracks that arrive while they grow give the windows and segments of the
// same tracks known in advance, when each frame waits for the points its
// feature box heights look at; fed at once, the heights (and so the features)
// differ.
TEST(TrackSegmenterTest, GrowingTracksGiveTheSegmentsOfFinishedOnes) {
  const ActionModel model = TrainModel("mda");
  const WindowClassifier classifier(model);
  const Scene scene = MarchThenStill();
  const double fps = 25;
  Track a = TrackOf(scene, fps, 1);
  // Box heights that vary from frame to frame, so the median over the height window matters.
  for (size_t i = 0; i < a.points.size(); ++i) a.points[i].box.h *= 1.0 + 0.15 * std::sin(0.7 * i);
  Track b = a;  // A second track over frames 30-119.
  b.local_id = 2;
  b.points = std::vector<TrackPoint>(a.points.begin() + 30, a.points.begin() + 120);
  const std::vector<Track> tracks = {a, b};
  SegmenterOptions options;
  options.reject_distance = 4;
  TrackSegmenter offline(classifier, options, tracks, fps);
  for (size_t i = 0; i < scene.frames.size(); ++i) offline.AddFrame(scene.frames[i], static_cast<int64_t>(i));
  const std::vector<ActionSegment> segments = offline.Finish();
  ASSERT_GE(segments.size(), 2u);

  const auto [windows, online_segments] = Online(classifier, options, tracks, scene, fps, true);
  ASSERT_EQ(windows.size(), 2u);
  for (const auto& [id, want] : offline.windows()) {
    const std::vector<WindowResult>& got = windows.at(id);
    ASSERT_EQ(got.size(), want.size()) << id;
    for (size_t w = 0; w < want.size(); ++w) {
      EXPECT_EQ(got[w].first_frame, want[w].first_frame);
      EXPECT_EQ(got[w].label, want[w].label);
      EXPECT_EQ(got[w].energy, want[w].energy) << id << " " << w;
      EXPECT_EQ(got[w].distance, want[w].distance) << id << " " << w;
    }
  }
  ASSERT_EQ(online_segments.size(), segments.size());
  for (size_t i = 0; i < segments.size(); ++i) {
    EXPECT_EQ(online_segments[i].track_local_id, segments[i].track_local_id);
    EXPECT_EQ(online_segments[i].label, segments[i].label);
    EXPECT_EQ(online_segments[i].start_frame, segments[i].start_frame);
    EXPECT_EQ(online_segments[i].end_frame, segments[i].end_frame);
    EXPECT_EQ(online_segments[i].score, segments[i].score);
  }

  const auto [eager, eager_segments] = Online(classifier, options, tracks, scene, fps, false);
  bool differs = false;
  for (const auto& [id, want] : offline.windows()) {
    for (size_t w = 0; w < want.size() && w < eager.at(id).size(); ++w) {
      differs |= eager.at(id)[w].energy != want[w].energy;
    }
  }
  EXPECT_TRUE(differs) << "the height window should matter in this test";
}

// A person who marches and stands in turn for about 800 frames (32 s at 25
// fps): more feature frames than an open track keeps before it classifies the
// windows already settled. The halts fall at other places relative to that
// moment as the still start varies in length.
TEST(TrackSegmenterTest, LongGrowingTracksKeepFewFeaturesAndTheSameSegments) {
  const ActionModel model = TrainModel("mda");
  const WindowClassifier classifier(model);
  const double fps = 25;
  const int lag = 13;  // Half the height window (1 s at 25 fps), rounded up.
  SegmenterOptions options;
  options.reject_distance = 4;
  for (int start = 0; start < 26; start += 2) {
    Scene scene;
    double x = Draw(Motion::kStill, 0, start + 1, 20, 9, &scene);
    for (int round = 0; round < 4; ++round) {
      x = Draw(Motion::kMarch, 1, 60, x, 10 + round, &scene);
      x = Draw(Motion::kStill, 0, 40, x, 20 + round, &scene);
      x = Draw(Motion::kMarch, -1, 60, x, 10 + round, &scene);  // The same pace back.
      x = Draw(Motion::kStill, 0, 40, x, 40 + round, &scene);
    }
    Track a = TrackOf(scene, fps, 1);
    for (size_t i = 0; i < a.points.size(); ++i) a.points[i].box.h *= 1.0 + 0.15 * std::sin(0.7 * i);
    TrackSegmenter offline(classifier, options, {a}, fps);
    size_t most_offline = 0;
    for (size_t i = 0; i < scene.frames.size(); ++i) {
      offline.AddFrame(scene.frames[i], static_cast<int64_t>(i));
      most_offline = std::max(most_offline, offline.stored_features());
    }
    EXPECT_LE(most_offline, 39u);  // A known track keeps one window (1.5 s) of frames.
    const std::vector<ActionSegment> segments = offline.Finish();
    ASSERT_GE(segments.size(), 2u);

    TrackSegmenter online(classifier, options, fps);
    size_t most = 0;
    const size_t n = scene.frames.size();
    for (size_t i = 0; i < n + lag; ++i) {
      if (i < n) online.AddTrackPoints(1, {a.points[i]}, i + 1 == n);
      if (i < static_cast<size_t>(lag)) continue;
      const int64_t frame = static_cast<int64_t>(i) - lag;
      ASSERT_TRUE(online.ReadyFor(frame)) << frame;
      online.AddFrame(scene.frames[static_cast<size_t>(frame)], frame);
      most = std::max(most, online.stored_features());
    }
    EXPECT_LE(most, 601u);  // Not the whole track.
    const std::vector<ActionSegment> online_segments = online.Finish();
    const std::vector<WindowResult>& want = offline.windows().at(1);
    const std::vector<WindowResult>& got = online.windows().at(1);
    ASSERT_EQ(got.size(), want.size()) << start;
    for (size_t w = 0; w < want.size(); ++w) {
      EXPECT_EQ(got[w].first_frame, want[w].first_frame) << start << " " << w;
      EXPECT_EQ(got[w].last_frame, want[w].last_frame) << start << " " << w;
      EXPECT_EQ(got[w].label, want[w].label) << start << " " << w;
      EXPECT_EQ(got[w].energy, want[w].energy) << start << " " << w;
      EXPECT_EQ(got[w].speed_h_s, want[w].speed_h_s) << start << " " << w;
    }
    ASSERT_EQ(online_segments.size(), segments.size()) << start;
    for (size_t i = 0; i < segments.size(); ++i) {
      EXPECT_EQ(online_segments[i].label, segments[i].label) << start;
      EXPECT_EQ(online_segments[i].start_frame, segments[i].start_frame) << start;
      EXPECT_EQ(online_segments[i].end_frame, segments[i].end_frame) << start;
    }
  }
}

// Windows are cut at kinematic change points: a window that straddles the
// halt at frame 80 sees only the side of its centre, so its box speed is the
// march's (centre before the halt) or about 0 (centre after it), where the
// uncut window mixes both.
TEST(TrackSegmenterTest, WindowsAreCutAtKinematicChanges) {
  const ActionModel model = TrainModel("mda");
  const WindowClassifier classifier(model);
  const Scene scene = MarchThenStill();
  const double fps = 25;
  const std::vector<Track> tracks = {TrackOf(scene, fps, 3)};
  SegmenterOptions options;
  options.reject_distance = 4;
  options.change_speed_h_s = 0;  // Uncut.
  SegmenterOptions cutting = options;
  cutting.change_speed_h_s = 0.3;
  const std::vector<WindowResult> a = WindowsOf(classifier, options, tracks, scene, fps, 3);
  const std::vector<WindowResult> b = WindowsOf(classifier, cutting, tracks, scene, fps, 3);
  ASSERT_EQ(a.size(), b.size());
  int straddling = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].first_frame, b[i].first_frame);  // Windows keep their nominal extent.
    const double centre = 0.5 * (a[i].first_frame + a[i].last_frame);
    if (a[i].first_frame > 74 || a[i].last_frame < 86 || std::abs(centre - 80) < 4) continue;
    ++straddling;
    if (centre > 80) {
      EXPECT_LT(b[i].speed_h_s, 0.05) << i;
      EXPECT_GT(a[i].speed_h_s, 0.1) << i;
    } else {
      EXPECT_GT(b[i].speed_h_s, a[i].speed_h_s + 0.05) << i;
    }
  }
  EXPECT_GE(straddling, 3);
}

// A person stands still for 2 s, then waves in place for 4 s: a waving arm
// lights only part of the feature image, which the peak energy (not the mean)
// tells from standing; the still part is standing, the wave is wave.
TEST(TrackSegmenterTest, WaveInPlaceIsNotStanding) {
  const ActionModel model = TrainModel("mda");
  const WindowClassifier classifier(model);
  Scene scene;
  Draw(Motion::kStill, 0, 50, 80, 7, &scene);
  Draw(Motion::kWave, 0, 100, 80, 8, &scene);
  const double fps = 25;
  const std::vector<Track> tracks = {TrackOf(scene, fps, 1)};
  SegmenterOptions options;
  TrackSegmenter segmenter(classifier, options, tracks, fps);
  for (size_t i = 0; i < scene.frames.size(); ++i) segmenter.AddFrame(scene.frames[i], static_cast<int64_t>(i));
  const std::vector<ActionSegment> segments = segmenter.Finish();
  ASSERT_EQ(segments.size(), 2u);
  EXPECT_EQ(segments[0].label, kStandingLabel);
  EXPECT_EQ(segments[1].label, "wave");
  EXPECT_NEAR(static_cast<double>(segments[1].start_frame), 50.0, 19.0);  // Half a window.
  const auto& windows = segmenter.windows().at(1);
  // Centre peak energy: about 0 when still, well above the standing threshold while waving.
  EXPECT_LT(windows.front().peak_energy, 0.5 * options.standing_peak_energy);
  EXPECT_GT(windows.back().peak_energy, 2 * options.standing_peak_energy);
  EXPECT_LT(windows.back().centre_speed_h_s, options.standing_speed_h_s);
}

// The fast gate: the same waving figure with a track box that slides at
// about 0.9 person heights per s (faster than any wave training sample, and
// than fast_speed_floor_h_s) cannot be labelled wave.
TEST(TrackSegmenterTest, FastWindowsAreNotInPlaceGestures) {
  const ActionModel model = TrainModel("mda");
  const WindowClassifier classifier(model);
  EXPECT_LT(classifier.FastSpeed("wave"), 0.1);
  EXPECT_GT(classifier.FastSpeed("march"), classifier.SlowSpeed("march"));
  Scene scene;
  Draw(Motion::kWave, 0, 100, 40, 9, &scene);
  for (size_t i = 0; i < scene.boxes.size(); ++i) scene.boxes[i].x += 1.5 * i;  // 1.5 px/frame, 40-px box.
  const double fps = 25;
  const std::vector<Track> tracks = {TrackOf(scene, fps, 2)};
  SegmenterOptions options;
  TrackSegmenter segmenter(classifier, options, tracks, fps);
  for (size_t i = 0; i < scene.frames.size(); ++i) segmenter.AddFrame(scene.frames[i], static_cast<int64_t>(i));
  segmenter.Finish();
  const auto& windows = segmenter.windows().at(2);
  ASSERT_FALSE(windows.empty());
  for (const WindowResult& w : windows) {
    EXPECT_GT(w.speed_h_s, 0.5);
    EXPECT_NE(w.label, "wave");
  }
}

// A slow walker to the left: the march on an 8.3-fps clock (a third of the
// speed, 0.3 person heights per s) travels under the model's 0.5 heights in
// a 1.5-s window. It is mirrored for its speed, as a 3-s training clip of it
// would be for its distance; without the speed rule it is not.
TEST(TrackSegmenterTest, SlowWalkerToTheLeftIsMirrored) {
  const ActionModel model = TrainModel("mda");
  const WindowClassifier classifier(model);
  ASSERT_TRUE(model.options.direction.mirror_leftward);
  Scene scene;
  Draw(Motion::kMarch, -1, 150, 140, 11, &scene);
  const double fps = 25.0 / 3;
  const std::vector<Track> tracks = {TrackOf(scene, fps, 4)};
  SegmenterOptions options;
  options.reject_distance = 4;
  SegmenterOptions distance_only = options;
  distance_only.mirror_min_speed_h_s = 0;
  const std::vector<WindowResult> a = WindowsOf(classifier, options, tracks, scene, fps, 4);
  const std::vector<WindowResult> b = WindowsOf(classifier, distance_only, tracks, scene, fps, 4);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GE(a.size(), 5u);
  for (size_t i = 0; i < a.size(); ++i) {
    ASSERT_LT(a[i].travel_h, -0.2) << i;
    ASSERT_GT(a[i].travel_h, -model.options.direction.min_travel_h) << i;
    EXPECT_TRUE(a[i].mirrored) << i;
    EXPECT_FALSE(b[i].mirrored) << i;
  }

  // A wave in place is never mirrored.
  Scene wave;
  Draw(Motion::kWave, 0, 100, 80, 12, &wave);
  for (const WindowResult& w : WindowsOf(classifier, options, {TrackOf(wave, 25, 5)}, wave, 25, 5)) {
    EXPECT_FALSE(w.mirrored);
  }
}

// The travel gate: a march on an 8.3-fps clock travels a third as fast as
// the training marches, too slow for march under a gate of 0.9 of their fast
// (90th percentile) speed, whether the gate is the option or the model's
// recommendation. The same track with ground positions that travel 1 m per
// frame (person height 1.7 m: far faster in depth than in the image) passes.
TEST(TrackSegmenterTest, TravelGateRulesOutLabelsTooFastForTheWindow) {
  ActionModel model = TrainModel("mda");
  Scene scene;
  Draw(Motion::kMarch, 1, 150, 20, 13, &scene);
  const double fps = 25.0 / 3;
  std::vector<Track> tracks = {TrackOf(scene, fps, 6)};
  SegmenterOptions options;
  options.reject_distance = 4;
  options.speed_gate = 0;  // The slow (10th percentile) gate would rule march out too.
  auto has_march = [](const WindowResult& w) {
    return std::any_of(w.candidates.begin(), w.candidates.end(),
                       [](const RankedLabel& r) { return r.label == "march"; });
  };
  {
    const WindowClassifier classifier(model);
    const std::vector<WindowResult> open = WindowsOf(classifier, options, tracks, scene, fps, 6);
    ASSERT_GE(open.size(), 5u);
    for (const WindowResult& w : open) {
      EXPECT_TRUE(has_march(w));
      EXPECT_LT(w.travel_h_s, 0.9 * classifier.FastSpeed("march"));
      EXPECT_EQ(w.travel_h_s, w.speed_h_s);  // No ground positions.
    }
    options.travel_gate = 0.9;
    for (const WindowResult& w : WindowsOf(classifier, options, tracks, scene, fps, 6)) EXPECT_FALSE(has_march(w));
  }
  model.options.travel_gate = 0.9;
  options.travel_gate = -1;
  const WindowClassifier classifier(model);
  for (const WindowResult& w : WindowsOf(classifier, options, tracks, scene, fps, 6)) EXPECT_FALSE(has_march(w));
  for (size_t i = 0; i < tracks[0].points.size(); ++i) {
    tracks[0].points[i].world_x_m = 0.0;
    tracks[0].points[i].world_y_m = static_cast<double>(i);
  }
  for (const WindowResult& w : WindowsOf(classifier, options, tracks, scene, fps, 6)) {
    EXPECT_TRUE(has_march(w));
    EXPECT_GT(w.travel_h_s, w.speed_h_s);
  }
}

// Footage faster than the model's training rate is sampled down to it.
TEST(TrackSegmenterTest, SamplesFastFootageDown) {
  ActionModel model = TrainModel("mda");
  model.options.fps = 10;
  const WindowClassifier classifier(model);
  SegmenterOptions options;
  const std::vector<Track> none;
  EXPECT_EQ(TrackSegmenter(classifier, options, none, 25).frame_step(), 3);  // 25 -> 8.3 fps
  EXPECT_EQ(TrackSegmenter(classifier, options, none, 30).frame_step(), 3);
  EXPECT_EQ(TrackSegmenter(classifier, options, none, 12).frame_step(), 1);  // within 1.5x
  EXPECT_EQ(TrackSegmenter(classifier, options, none, 50).frame_step(), 5);
}

// The rejection distance: the option when given, else the model's recommendation, else the default.
TEST(TrackSegmenterTest, RejectDistanceFromOptionsModelOrDefault) {
  ActionModel model = TrainModel("mda");
  const std::vector<Track> none;
  SegmenterOptions options;
  {
    const WindowClassifier classifier(model);
    EXPECT_EQ(TrackSegmenter(classifier, options, none, 25).reject_distance(), kDefaultRejectDistance);
  }
  model.reject_distance = 1.7;
  const WindowClassifier classifier(model);
  EXPECT_EQ(TrackSegmenter(classifier, options, none, 25).reject_distance(), 1.7);
  options.reject_distance = 3;
  EXPECT_EQ(TrackSegmenter(classifier, options, none, 25).reject_distance(), 3);
}

TEST(SegmenterOptionsTest, Validate) {
  SegmenterOptions options;
  EXPECT_TRUE(options.Validate().ok());
  options.stride_s = 2 * options.window_s;
  EXPECT_FALSE(options.Validate().ok());
  options = SegmenterOptions();
  options.reject_distance = 5;
  EXPECT_NE(options.Validate().message().find("reject_distance"), std::string::npos);
}

}  // namespace
}  // namespace vidx
