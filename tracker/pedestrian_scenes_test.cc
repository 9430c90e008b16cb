// Pedestrian-level behaviour on synthetic scenes with exact ground truth
// (tests/support/synthetic_scene.h).
#include <cmath>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "tests/support/synthetic_scene.h"
#include "tracker/tracker.h"

namespace vidx {
namespace {

TrackerOptions SceneOptions() {
  TrackerOptions options;
  options.background.training_period_s = 2.0;
  options.working_height = 0;
  options.pedestrian.model = PedestrianModel::k2D2D;
  options.pedestrian.person_height_frame_h = 40.0 / 240;  // The figures' 16 x 40 px.
  options.pedestrian.person_width_ratio = 0.4;
  options.min_track_s = 0;
  return options;
}

TrackingResult RunTracker(const SyntheticVideo& video, const TrackerOptions& options, const TrackerSetup& setup = {}) {
  Tracker tracker(options, setup);
  for (size_t i = 0; i < video.frames.size(); ++i) {
    tracker.ProcessFrame(video.frames[i], static_cast<int64_t>(i), video.TimestampMs(static_cast<int64_t>(i)));
  }
  return tracker.Finish();
}

const SyntheticTruth* TruthAt(const SyntheticVideo& video, int64_t frame, int64_t id) {
  for (const SyntheticTruth& t : video.truth) {
    if (t.frame_index == frame && t.id == id) return &t;
  }
  return nullptr;
}

// The track whose box best overlaps `box` at `frame` (IoU >= 0.3), or 0.
int64_t TrackAt(const TrackingResult& result, int64_t frame, const BoxPx& box) {
  int64_t best = 0;
  double best_iou = 0.3;
  for (const Track& track : result.tracks) {
    for (const TrackPoint& p : track.points) {
      if (p.frame_index == frame && IoU(p.box, box) >= best_iou) {
        best_iou = IoU(p.box, box);
        best = track.local_id;
      }
    }
  }
  return best;
}

// The track on person `id` at `frame` (TrackAt on its true box), or 0 when
// the person is not in the frame.
int64_t TrackOfPerson(const TrackingResult& result, const SyntheticVideo& video, int64_t frame, int64_t id) {
  const SyntheticTruth* truth = TruthAt(video, frame, id);
  return truth == nullptr ? 0 : TrackAt(result, frame, truth->box);
}

// Number of pedestrian tracks that have a point at `frame`.
int AliveAt(const TrackingResult& result, int64_t frame) {
  int n = 0;
  for (const Track& track : result.tracks) {
    for (const TrackPoint& p : track.points) n += p.frame_index == frame ? 1 : 0;
  }
  return n;
}

// A counter of the result's summary; 0 when it was never counted.
double Counter(const TrackingResult& result, const std::string& name) {
  auto it = result.summary.find(name);
  return it == result.summary.end() ? 0.0 : it->second;
}

SyntheticFigure Walker(int64_t id, cv::Scalar color, PathPoint from, PathPoint to) {
  SyntheticFigure f;
  f.id = id;
  f.color_bgr = color;
  f.path = {from, to};
  return f;
}

TEST(PedestrianScenesTest, TwoWalkersWhoCrossKeepTheirIdentities) {
  SyntheticScene scene;
  scene.frame_count = 50;
  scene.figures.push_back(Walker(1, {40, 40, 200}, {0, 30, 120}, {49, 290, 120}));
  scene.figures.push_back(Walker(2, {200, 60, 40}, {0, 290, 124}, {49, 30, 124}));
  const SyntheticVideo video = RenderSyntheticScene(scene);
  const TrackingResult result = RunTracker(video, SceneOptions());
  const int64_t a_before = TrackOfPerson(result, video, 8, 1);
  const int64_t b_before = TrackOfPerson(result, video, 8, 2);
  const int64_t a_after = TrackOfPerson(result, video, 44, 1);
  const int64_t b_after = TrackOfPerson(result, video, 44, 2);
  ASSERT_NE(a_before, 0);
  ASSERT_NE(b_before, 0);
  EXPECT_NE(a_before, b_before);
  EXPECT_EQ(a_after, a_before);
  EXPECT_EQ(b_after, b_before);
  EXPECT_EQ(AliveAt(result, 44), 2);
}

TEST(PedestrianScenesTest, WalkerHiddenOneSecondBehindOccluderKeepsItsIdentity) {
  SyntheticScene scene;
  scene.frame_count = 50;
  // 6 px per frame; the occluder is 76 px wide: fully hidden for 10 frames = 1 s.
  scene.figures.push_back(Walker(1, {40, 40, 200}, {0, 20, 120}, {49, 314, 120}));
  scene.occluders.push_back({BoxPx{130, 90, 76, 60}, cv::Scalar(70, 150, 90)});
  const SyntheticVideo video = RenderSyntheticScene(scene);
  int hidden = 0;
  for (const SyntheticTruth& t : video.truth) hidden += t.visible_fraction == 0 ? 1 : 0;
  ASSERT_GE(hidden, 10);  // At least one second fully hidden.
  const TrackingResult result = RunTracker(video, SceneOptions());
  const int64_t before = TrackOfPerson(result, video, 10, 1);
  const int64_t after = TrackOfPerson(result, video, 45, 1);
  ASSERT_NE(before, 0);
  EXPECT_EQ(after, before);
  EXPECT_EQ(result.tracks.size(), 1u);
}

TEST(PedestrianScenesTest, PersonSeenAsTwoBlobsStaysOnePedestrian) {
  SyntheticScene scene;
  scene.frame_count = 40;
  SyntheticFigure f = Walker(1, {40, 40, 200}, {0, 40, 120}, {39, 280, 120});
  f.gap_fraction = 0.2;  // An 8 px band across the middle is not drawn: two blobs.
  scene.figures.push_back(f);
  const SyntheticVideo video = RenderSyntheticScene(scene);
  const TrackingResult result = RunTracker(video, SceneOptions());
  EXPECT_GE(result.summary.at("blobs"), 1.8 * 40);  // Really two blobs a frame.
  ASSERT_EQ(result.tracks.size(), 1u);
  for (int64_t frame : {10, 20, 30}) {
    EXPECT_EQ(AliveAt(result, frame), 1);
    EXPECT_EQ(TrackOfPerson(result, video, frame, 1), result.tracks[0].local_id);
  }
}

TEST(PedestrianScenesTest, ThreePeopleWalkingTogetherAsOneBlobBecomeThree) {
  SyntheticScene scene;
  scene.frame_count = 50;
  // Side by side, touching: one 48 px wide blob, 5 px per frame.
  scene.figures.push_back(Walker(1, {40, 40, 200}, {0, 20, 120}, {49, 265, 120}));
  scene.figures.push_back(Walker(2, {200, 60, 40}, {0, 36, 120}, {49, 281, 120}));
  scene.figures.push_back(Walker(3, {60, 180, 60}, {0, 52, 120}, {49, 297, 120}));
  const SyntheticVideo video = RenderSyntheticScene(scene);
  const TrackingResult result = RunTracker(video, SceneOptions());
  for (int64_t frame : {35, 45}) {
    EXPECT_EQ(AliveAt(result, frame), 3) << "frame " << frame;
    std::set<int64_t> matched;
    for (int64_t id : {1, 2, 3}) matched.insert(TrackOfPerson(result, video, frame, id));
    matched.erase(0);
    EXPECT_EQ(matched.size(), 3u) << "frame " << frame;
  }
}

// Two differently dressed people walk up to each other and stand together,
// one partly behind the other, so that their boxes overlap (IoU > 0.5): the
// duplicate rule alone would delete the younger; their appearances, learnt
// while each was alone, keep both.
TEST(PedestrianScenesTest, TwoPeopleStandingTogetherAreNotADuplicate) {
  SyntheticScene scene;
  scene.frame_count = 100;
  SyntheticFigure a = Walker(1, {40, 40, 200}, {0, 20, 120}, {45, 150, 120});
  a.path.push_back({99, 150, 120});
  SyntheticFigure b = Walker(2, {200, 160, 40}, {0, 300, 121}, {55, 156, 121});
  b.path.push_back({99, 156, 121});
  a.width_px = b.width_px = 10;
  scene.figures = {a, b};
  const SyntheticVideo video = RenderSyntheticScene(scene);
  TrackerOptions options = SceneOptions();
  options.pedestrian.person_width_ratio = 0.6;  // 24 px.
  const TrackingResult with_appearance = RunTracker(video, options);
  EXPECT_EQ(AliveAt(with_appearance, 95), 2);
  const int64_t a_track = TrackOfPerson(with_appearance, video, 95, 1);
  const int64_t b_track = TrackOfPerson(with_appearance, video, 95, 2);
  EXPECT_NE(a_track, 0);
  EXPECT_NE(b_track, 0);
  EXPECT_NE(a_track, b_track);
  EXPECT_EQ(a_track, TrackOfPerson(with_appearance, video, 30, 1));
  EXPECT_EQ(b_track, TrackOfPerson(with_appearance, video, 30, 2));

  options.pedestrian.appearance.duplicate_min_distance = 1.0;  // Boxes alone decide.
  const TrackingResult boxes_only = RunTracker(video, options);
  EXPECT_EQ(AliveAt(boxes_only, 95), 1);
}

// Two differently dressed people walk up to each other until one hides the
// other, and walk back the way they came. Constant-velocity prediction
// carries each box on through the meeting, onto the other person; their
// appearances, learnt while alone, swap the identities back once they are
// apart.
TEST(PedestrianScenesTest, PeopleWhoMeetAndTurnBackKeepTheirIdentities) {
  SyntheticScene scene;
  scene.frame_count = 130;
  SyntheticFigure a = Walker(1, {40, 40, 200}, {0, 20, 120}, {50, 160, 120});
  a.path.push_back({129, 20, 120});
  SyntheticFigure b = Walker(2, {200, 160, 40}, {0, 300, 121}, {50, 160, 121});
  b.path.push_back({129, 300, 121});
  scene.figures = {a, b};
  const SyntheticVideo video = RenderSyntheticScene(scene);
  TrackerOptions options = SceneOptions();
  const TrackingResult result = RunTracker(video, options);
  const int64_t a_before = TrackOfPerson(result, video, 35, 1);
  const int64_t b_before = TrackOfPerson(result, video, 35, 2);
  ASSERT_NE(a_before, 0);
  ASSERT_NE(b_before, 0);
  ASSERT_NE(a_before, b_before);
  EXPECT_EQ(TrackOfPerson(result, video, 120, 1), a_before);
  EXPECT_EQ(TrackOfPerson(result, video, 120, 2), b_before);
  EXPECT_EQ(Counter(result, "identity_swaps"), 1);

  // Without the swap the boxes come out on the wrong people (and then the
  // appearance change gives each a new track).
  options.pedestrian.appearance.swap_margin = 2;
  const TrackingResult no_swap = RunTracker(video, options);
  const int64_t a_no_swap = TrackOfPerson(no_swap, video, 35, 1);
  ASSERT_NE(a_no_swap, 0);
  EXPECT_NE(TrackOfPerson(no_swap, video, 120, 1), a_no_swap);
  EXPECT_EQ(Counter(no_swap, "identity_swaps"), 0);
}

// One person walks to the middle and leaves the view there (the figure ends)
// the moment another, dressed differently, steps out at the same spot and
// walks on: one blob throughout, but two people, so two tracks.
TEST(PedestrianScenesTest, BoxLeftOnAnotherPersonStartsANewTrack) {
  SyntheticScene scene;
  scene.frame_count = 120;
  SyntheticFigure a = Walker(1, {40, 40, 200}, {0, 20, 120}, {60, 160, 120});
  SyntheticFigure b = Walker(2, {200, 160, 40}, {61, 162, 120}, {119, 300, 120});
  scene.figures = {a, b};
  const SyntheticVideo video = RenderSyntheticScene(scene);
  TrackerOptions options = SceneOptions();
  const TrackingResult result = RunTracker(video, options);
  const int64_t a_track = TrackOfPerson(result, video, 50, 1);
  const int64_t b_track = TrackOfPerson(result, video, 110, 2);
  ASSERT_NE(a_track, 0);
  ASSERT_NE(b_track, 0);
  EXPECT_NE(a_track, b_track);
  EXPECT_EQ(Counter(result, "identity_changes"), 1);

  options.pedestrian.appearance.change_distance = 1;  // Off: one track over both people.
  const TrackingResult boxes_only = RunTracker(video, options);
  EXPECT_EQ(TrackOfPerson(boxes_only, video, 50, 1), TrackOfPerson(boxes_only, video, 110, 2));
}

TEST(PedestrianScenesTest, TreeInTheWindCreatesNoPedestrian) {
  SyntheticScene scene;
  scene.frame_count = 60;
  SyntheticDistractor tree;
  tree.center_x_px = 200;
  tree.center_y_px = 80;
  tree.radius_x_px = 10;
  tree.radius_y_px = 14;
  tree.amplitude_px = 6;
  tree.period_frames = 6;
  scene.distractors.push_back(tree);
  const SyntheticVideo video = RenderSyntheticScene(scene);
  const TrackingResult result = RunTracker(video, SceneOptions());
  EXPECT_GT(result.summary.at("blobs"), 0);  // The tree does make blobs...
  EXPECT_EQ(result.tracks.size(), 0u);       // ...but no pedestrian.
}

TEST(PedestrianScenesTest, CalibratedCameraEkfGroundSpeedWithinFivePercent) {
  SyntheticScene scene;
  scene.frame_count = 50;
  scene.camera = SyntheticCamera{};  // 6 m high, 30 deg tilt, f = 300 px, 320 x 240.
  SyntheticFigure f;
  f.width_m = 0.6;
  f.height_m = 1.75;
  // 1.4 m/s along x at 10 m: 6.86 m in 49 frames at 10 fps.
  f.path = {{0, -3.43, 10}, {49, 3.43, 10}};
  scene.figures.push_back(f);
  const SyntheticVideo video = RenderSyntheticScene(scene);
  TrackerOptions options = SceneOptions();
  options.pedestrian.model = PedestrianModel::k3D3D;
  options.pedestrian.object_height_m = 1.75;
  options.pedestrian.object_width_m = 0.6;
  TrackerSetup setup;
  HeightTiltCamera spec;
  setup.camera = Camera::FromHeightTilt(spec);
  const TrackingResult result = RunTracker(video, options, setup);
  ASSERT_EQ(result.tracks.size(), 1u);
  const Track& track = result.tracks[0];
  ASSERT_GE(track.points.size(), 30u);
  double speed = 0;
  int n = 0;
  for (size_t i = track.points.size() - 10; i < track.points.size(); ++i) {
    const TrackPoint& p = track.points[i];
    ASSERT_TRUE(p.world_x_m.has_value());
    speed += std::hypot(p.velocity_x, p.velocity_y);
    ++n;
  }
  speed /= n;
  EXPECT_NEAR(speed, 1.4, 0.05 * 1.4);
  // Ground position within 0.3 m of the truth at the end.
  const TrackPoint& last = track.points.back();
  const SyntheticTruth* truth = TruthAt(video, last.frame_index, 1);
  ASSERT_NE(truth, nullptr);
  EXPECT_NEAR(*last.world_x_m, *truth->world_x_m, 0.3);
  EXPECT_NEAR(*last.world_y_m, *truth->world_y_m, 0.3);
}

TEST(PedestrianScenesTest, CalibrationCarriesOverToSizesOfTheSameAspectOnly) {
  TrackerSetup setup;
  setup.camera = Camera::FromHeightTilt(HeightTiltCamera{});  // 320 x 240.
  EXPECT_TRUE(ValidateTrackerSetup(TrackerOptions{}, setup, 320, 240).ok());
  EXPECT_TRUE(ValidateTrackerSetup(TrackerOptions{}, setup, 768, 576).ok());
  const Status status = ValidateTrackerSetup(TrackerOptions{}, setup, 640, 360);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("640x360"), std::string::npos) << status.message();
  EXPECT_NE(status.message().find("320x240"), std::string::npos);
  // CIF: 352 x 288 pixels of aspect 12:11 show a 4:3 picture.
  setup.pixel_aspect = 12.0 / 11;
  EXPECT_TRUE(ValidateTrackerSetup(TrackerOptions{}, setup, 352, 288).ok());
  setup.pixel_aspect = 1;
  EXPECT_FALSE(ValidateTrackerSetup(TrackerOptions{}, setup, 352, 288).ok());
}

}  // namespace
}  // namespace vidx
