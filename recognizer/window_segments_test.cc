#include "recognizer/window_segments.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace vidx {
namespace {

WindowResult Window(int first, int last, const std::string& label, double score = 0.5) {
  WindowResult w;
  w.first_point = first;
  w.last_point = last;
  w.first_frame = first;
  w.last_frame = last;
  w.label = label;
  w.score = score;
  w.margin = score;
  return w;
}

Track LinearTrack(int points, double fps) {
  Track track;
  track.local_id = 7;
  for (int i = 0; i < points; ++i) {
    TrackPoint p;
    p.frame_index = i;
    p.timestamp_ms = 1000.0 * i / fps;
    p.box = BoxPx{0, 0, 10, 40};
    track.points.push_back(p);
  }
  return track;
}

TEST(SegmentsFromWindowsTest, OwnershipHysteresisAndMinimumDuration) {
  const Track track = LinearTrack(100, 10);  // 10 s at 10 fps.
  SegmenterOptions options;
  options.hysteresis_windows = 2;
  options.min_segment_s = 1.0;
  std::vector<WindowResult> windows;
  // Windows of 15 points every 5 points: ends 14, 19, ..., 99 (18 windows).
  std::vector<std::string> labels = {"walk", "walk", "walk", "run", "walk", "walk", "walk", "walk", "run",
                                     "run",  "run",  "run",  "run", "run",  "run",  "run",  "run",  "run"};
  for (int i = 0; i < 18; ++i) windows.push_back(Window(5 * i, 5 * i + 14, labels[i], i < 8 ? 0.4 : 0.8));
  const std::vector<ActionSegment> segments = SegmentsFromWindows(track, windows, options);
  // The lone "run" at window 3 is flicker (hysteresis); walk ends at the
  // midpoint of the centres of windows 7 (point 42) and 8 (point 47).
  ASSERT_EQ(segments.size(), 2u);
  EXPECT_EQ(segments[0].label, "walk");
  EXPECT_EQ(segments[0].start_frame, 0);
  EXPECT_EQ(segments[0].end_frame, 44);
  EXPECT_EQ(segments[1].label, "run");
  EXPECT_EQ(segments[1].start_frame, 45);
  EXPECT_EQ(segments[1].end_frame, 99);
  EXPECT_EQ(segments[1].track_local_id, 7);
  EXPECT_NEAR(segments[1].end_ms, 9900, 1e-9);
  EXPECT_NEAR(segments[1].score, 0.8, 1e-12);
  // Walk's score is the mean of its own windows (the flicker window is not walk).
  EXPECT_NEAR(segments[0].score, 0.4, 1e-12);

  // A short stable piece (2 windows = 1 s... shorter with a larger minimum) joins
  // the neighbour with the higher score.
  options.min_segment_s = 3.0;
  labels = {"walk", "walk", "walk", "walk", "walk", "walk", "bow", "bow", "run",
            "run",  "run",  "run",  "run",  "run",  "run",  "run", "run", "run"};
  windows.clear();
  for (int i = 0; i < 18; ++i) windows.push_back(Window(5 * i, 5 * i + 14, labels[i], i < 6 ? 0.3 : 0.9));
  const std::vector<ActionSegment> merged = SegmentsFromWindows(track, windows, options);
  ASSERT_EQ(merged.size(), 2u);
  EXPECT_EQ(merged[0].label, "walk");
  EXPECT_EQ(merged[1].label, "run");
  EXPECT_EQ(merged[1].start_frame, merged[0].end_frame + 1);
  EXPECT_LT(merged[1].start_frame, 40);  // "bow" went to run, the better neighbour.
}

// A walker at 0.5 heights/s who stops at 4 s, and at 7 s runs back at 1.5
// heights/s: two change points, at the stop and at the start.

TEST(LabelStillSpansTest, CommonestLabelOrStanding) {
  const Track track = LinearTrack(100, 10);  // Window centres 0.5 s apart.
  SegmenterOptions options;
  options.still_standing_share = 0.4;
  options.still_min_s = 1.5;  // No run of standing windows below is long enough to split a span.
  // Windows of 15 points every 5 points; centres 7, 12, ..., 92.
  const std::vector<std::string> labels = {"walk",     "walk",     "bow",  "raise", "standing", "standing",
                                           "bow",      "bow",      "wave", "walk",  "walk",     "standing",
                                           "standing", "standing", "wave", "walk",  "walk",     "walk"};
  std::vector<WindowResult> windows;
  for (int i = 0; i < 18; ++i) windows.push_back(Window(5 * i, 5 * i + 14, labels[i], 0.1 * (i % 3)));
  // Span 1 holds the windows centred 17-42 (bow, raise, standing x2, bow, bow):
  // 2 of 6 standing (< 40%), bow 3 of the other 4. Span 2 holds those
  // centred 57-77 (walk, standing x3, wave): 3 of 5 standing.
  const std::vector<StillSpan> spans = {{15, 44}, {55, 79}};
  LabelStillSpans(track, spans, options, &windows);
  const std::vector<std::string> expected = {"walk",     "walk",     "bow",      "bow",  "bow",      "bow",
                                             "bow",      "bow",      "wave",     "walk", "standing", "standing",
                                             "standing", "standing", "standing", "walk", "walk",     "walk"};
  for (int i = 0; i < 18; ++i) EXPECT_EQ(windows[i].label, expected[i]) << i;
  // Their score is the share of the span that agreed: bow 3 of 6, standing 3 of 5.
  EXPECT_NEAR(windows[4].score, 0.5, 1e-12);
  EXPECT_NEAR(windows[12].score, 0.6, 1e-12);
  EXPECT_NEAR(windows[9].score, 0.0, 1e-12);  // Outside: its own.
  // A higher standing share: span 1 is not standing either way, span 2 is
  // now its commonest other label: walk and wave have one window each, and
  // wave's scores higher (0.2 against 0.1).
  windows.clear();
  for (int i = 0; i < 18; ++i) windows.push_back(Window(5 * i, 5 * i + 14, labels[i], 0.1 * (i % 3)));
  options.still_standing_share = 0.7;
  LabelStillSpans(track, spans, options, &windows);
  for (int i = 10; i <= 14; ++i) EXPECT_EQ(windows[i].label, "wave") << i;
  EXPECT_EQ(windows[3].label, "bow");
  EXPECT_EQ(windows[9].label, "walk");

  // A person who stands for 3.5 s, then waves: 6 of 18 standing windows are
  // fewer than 40%, but they own 3.45 s (from the track's start to the
  // midpoint of centres 32 and 37), so the span splits there.
  windows.clear();
  for (int i = 0; i < 18; ++i) windows.push_back(Window(5 * i, 5 * i + 14, i < 6 ? "standing" : "wave"));
  options.still_standing_share = 0.4;
  options.still_min_s = 1.0;
  LabelStillSpans(track, {{0, 99}}, options, &windows);
  for (int i = 0; i < 18; ++i) EXPECT_EQ(windows[i].label, i < 6 ? "standing" : "wave") << i;
  options.still_min_s = 4.0;  // Now the run is too short to split: all wave.
  LabelStillSpans(track, {{0, 99}}, options, &windows);
  for (int i = 0; i < 18; ++i) EXPECT_EQ(windows[i].label, "wave") << i;
}

TEST(SegmentsFromWindowsTest, EmptyAndSingleWindow) {
  const Track track = LinearTrack(8, 10);
  SegmenterOptions options;
  EXPECT_TRUE(SegmentsFromWindows(track, {}, options).empty());
  const auto one = SegmentsFromWindows(track, {Window(0, 7, "walk")}, options);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].start_frame, 0);
  EXPECT_EQ(one[0].end_frame, 7);
}

// The scene's boxes as track `id`, one point per frame at `fps`.
}  // namespace
}  // namespace vidx
