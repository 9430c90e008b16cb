#include "synth/composite_scene.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

namespace vidx {
namespace {

const std::string kMocapDir = std::string(VIDX_SHARED_DATA_DIR) + "/mocap-bandai";

bool HaveMocap() { return std::filesystem::exists(kMocapDir + "/index.csv"); }

#define SKIP_WITHOUT_MOCAP() \
  if (!HaveMocap()) GTEST_SKIP() << "mocap-bandai not found at " << kMocapDir << " (../shared/data)"

cv::Mat PlainPlate(const CompositeSceneOptions& o) {
  return cv::Mat(o.image_height_px, o.image_width_px, CV_8UC3, cv::Scalar(128, 128, 128));
}

// `people` rendered clean (no blur, no noise).
CompositeSceneOptions CleanSceneOptions(const std::string& people, uint64_t seed) {
  CompositeSceneOptions o;
  o.people = people;
  o.noise_sigma_gray = 0;
  o.blur_sigma_px = 0;
  o.seed = seed;
  return o;
}

// One walker who waves, clean rendering over a plain plate.
CompositeSceneOptions SingleWalkerOptions() {
  return CleanSceneOptions("left 0.2 470: walk 2.5, wave-right-hand 3, run 1", 5);
}

// Two people walking towards each other on nearby rows.
CompositeSceneOptions CrossingOptions() {
  return CleanSceneOptions("left 0.2 470: walk 3, run 1; right 0.2 440: run 2", 9);
}

const CompositeScene& SingleWalker() {
  static const CompositeScene* scene = [] {
    const CompositeSceneOptions o = SingleWalkerOptions();
    auto s = RenderCompositeScene(o, PlainPlate(o), kMocapDir);
    EXPECT_TRUE(s.ok()) << s.status().ToString();
    return new CompositeScene(s.ok() ? std::move(*s) : CompositeScene{});
  }();
  return *scene;
}

std::vector<CompositeGtBox> BoxesOf(const CompositeScene& scene, int id) {
  std::vector<CompositeGtBox> out;
  for (const CompositeGtBox& b : scene.boxes) {
    if (b.id == id) out.push_back(b);
  }
  return out;
}

std::vector<ActionSegment> SegmentsOf(const CompositeScene& scene, int id) {
  std::vector<ActionSegment> out;
  for (const ActionSegment& s : scene.segments) {
    if (s.track_local_id == id) out.push_back(s);
  }
  return out;
}

TEST(CompositePeopleTest, ParsesAndFormatsRoundTrip) {
  auto people = ParseCompositePeople("left 1 470: walk 4, wave-right-hand 2.5; right 0 430:run 3");
  ASSERT_TRUE(people.ok()) << people.status().ToString();
  ASSERT_EQ(people->size(), 2u);
  EXPECT_TRUE((*people)[0].enter_from_left);
  EXPECT_DOUBLE_EQ((*people)[0].foot_row_px, 470);
  ASSERT_EQ((*people)[0].actions.size(), 2u);
  EXPECT_EQ((*people)[0].actions[1].label, "wave-right-hand");
  EXPECT_DOUBLE_EQ((*people)[0].actions[1].duration_s, 2.5);
  EXPECT_FALSE((*people)[1].enter_from_left);
  auto again = ParseCompositePeople(FormatCompositePeople(*people));
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(FormatCompositePeople(*again), FormatCompositePeople(*people));
}

TEST(CompositePeopleTest, RejectsMalformedPeople) {
  EXPECT_FALSE(ParseCompositePeople("up 1 470: walk 4").ok());
  EXPECT_FALSE(ParseCompositePeople("left x 470: walk 4").ok());
  EXPECT_FALSE(ParseCompositePeople("left 1 470 walk 4").ok());
  EXPECT_FALSE(ParseCompositePeople("left 1 470: walk four").ok());
}

TEST(CompositeSceneOptionsTest, ValidateNamesTheBadField) {
  CompositeSceneOptions o;
  EXPECT_TRUE(o.Validate().ok()) << o.Validate().ToString();
  o.fps = 0;
  EXPECT_NE(o.Validate().message().find("fps"), std::string::npos);
  o = CompositeSceneOptions();
  o.people = "left 1 470: standing 2, walk 3";
  EXPECT_NE(o.Validate().message().find("travelling"), std::string::npos);
  o = CompositeSceneOptions();
  o.people = "left 1 900: walk 3";
  EXPECT_NE(o.Validate().message().find("foot_row_px"), std::string::npos);
  o = CompositeSceneOptions();
  o.far_row_px = 600;
  EXPECT_NE(o.Validate().message().find("far_row_px"), std::string::npos);
}

TEST(CompositeSceneTest, UnknownLabelAndTooLongWalkAreErrors) {
  SKIP_WITHOUT_MOCAP();
  CompositeSceneOptions o;
  o.people = "left 0 470: walk 2, juggle 2";
  auto s = RenderCompositeScene(o, PlainPlate(o), kMocapDir);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.status().message().find("juggle"), std::string::npos);
  // Running for 8 s leaves the frame long before the wave.
  o.people = "left 0 470: run 8, wave-right-hand 3";
  s = RenderCompositeScene(o, PlainPlate(o), kMocapDir);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.status().message().find("out of view"), std::string::npos) << s.status().ToString();
}

TEST(CompositeSceneTest, BoxesCoverTheRenderedPixels) {
  SKIP_WITHOUT_MOCAP();
  const CompositeScene& scene = SingleWalker();
  ASSERT_FALSE(scene.frames.empty());
  const cv::Mat plate = PlainPlate(scene.options);
  int checked = 0;
  for (const CompositeGtBox& b : scene.boxes) {
    if (b.frame_index % 5 != 0) continue;
    const cv::Mat& frame = scene.frames[b.frame_index];
    ASSERT_EQ(frame.type(), CV_8UC3);
    cv::Mat diff, gray;
    cv::absdiff(frame, plate, diff);
    cv::cvtColor(diff, gray, cv::COLOR_BGR2GRAY);
    // Pixels changed by more than a faint anti-aliasing fringe (cv::LINE_AA bleeds about a pixel).
    cv::Mat mask = gray > 12;
    std::vector<cv::Point> pts;
    cv::findNonZero(mask, pts);
    ASSERT_FALSE(pts.empty()) << "frame " << b.frame_index;
    const cv::Rect r = cv::boundingRect(pts);
    // Every changed pixel lies in the box (2 px of slack: cv::LINE_AA fills bleed about a pixel past the edge).
    EXPECT_GE(r.x, b.box.x - 2.0) << "frame " << b.frame_index;
    EXPECT_GE(r.y, b.box.y - 2.0) << "frame " << b.frame_index;
    EXPECT_LE(r.x + r.width, b.box.Right() + 2.0) << "frame " << b.frame_index;
    EXPECT_LE(r.y + r.height, b.box.Bottom() + 2.0) << "frame " << b.frame_index;
    // And the box is tight: the changed pixels span it.
    const BoxPx px{static_cast<double>(r.x), static_cast<double>(r.y), static_cast<double>(r.width),
                   static_cast<double>(r.height)};
    EXPECT_GT(IoU(px, b.box), 0.9) << "frame " << b.frame_index;
    ++checked;
  }
  EXPECT_GT(checked, 20);
}

TEST(CompositeSceneTest, SegmentsTileThePresenceWithTheLabelsInOrder) {
  SKIP_WITHOUT_MOCAP();
  const CompositeScene& scene = SingleWalker();
  const std::vector<CompositeGtBox> boxes = BoxesOf(scene, 1);
  const std::vector<ActionSegment> segments = SegmentsOf(scene, 1);
  ASSERT_FALSE(boxes.empty());
  ASSERT_EQ(segments.size(), 3u);
  EXPECT_EQ(segments[0].label, "walk");
  EXPECT_EQ(segments[1].label, "wave-right-hand");
  EXPECT_EQ(segments[2].label, "run");
  EXPECT_EQ(segments.front().start_frame, boxes.front().frame_index);
  EXPECT_EQ(segments.back().end_frame, boxes.back().frame_index);
  for (size_t i = 1; i < segments.size(); ++i) EXPECT_EQ(segments[i].start_frame, segments[i - 1].end_frame + 1);
  // Boxes on every frame of the presence.
  EXPECT_EQ(static_cast<int64_t>(boxes.size()), boxes.back().frame_index - boxes.front().frame_index + 1);
  // The wave lasts its 3 s (75 frames at 25 fps).
  EXPECT_EQ(segments[1].end_frame - segments[1].start_frame + 1, 75);
  EXPECT_DOUBLE_EQ(segments[1].start_ms, segments[1].start_frame * 40.0);
  // The person walks in from the left edge: the first box touches it.
  EXPECT_LT(boxes.front().box.x, 1.0);
  EXPECT_GT(boxes.front().frame_index, 0);
}

TEST(CompositeSceneTest, WalkMovesInTheTravelDirectionAndTheWaveStaysPut) {
  SKIP_WITHOUT_MOCAP();
  const CompositeScene& scene = SingleWalker();
  const std::vector<CompositeGtBox> boxes = BoxesOf(scene, 1);
  const std::vector<ActionSegment> segments = SegmentsOf(scene, 1);
  ASSERT_EQ(segments.size(), 3u);
  std::map<int64_t, BoxPx> by_frame;
  for (const CompositeGtBox& b : boxes) by_frame[b.frame_index] = b.box;
  // Walking in: from 1 s into the walk to its end (fully in view), the bottom centre moves right.
  const ActionSegment& walk = segments[0];
  const BoxPx a = by_frame.at(walk.end_frame - 25), b = by_frame.at(walk.end_frame);
  EXPECT_GT(b.CenterX() - a.CenterX(), 40.0) << "a walk covers more than 40 px a second at row 470";
  // Waving, away from the transitions: the feet stay put.
  const ActionSegment& wave = segments[1];
  double lo = 1e9, hi = -1e9, bottom_lo = 1e9, bottom_hi = -1e9;
  for (int64_t f = wave.start_frame + 15; f <= wave.end_frame - 15; ++f) {
    const BoxPx& box = by_frame.at(f);
    lo = std::min(lo, box.CenterX());
    hi = std::max(hi, box.CenterX());
    bottom_lo = std::min(bottom_lo, box.Bottom());
    bottom_hi = std::max(bottom_hi, box.Bottom());
  }
  // The box holds the raised arm, so its centre sways with the wave (the
  // looped part of the take raises and lowers the hand); a walk would move
  // it 40 px a second.
  EXPECT_LT(hi - lo, 16.0);
  EXPECT_LT(bottom_hi - bottom_lo, 4.0);
  EXPECT_NEAR(bottom_hi, 470, 4.0);
}

TEST(CompositeSceneTest, WalkBackMovesAgainstTheHeading) {
  SKIP_WITHOUT_MOCAP();
  CompositeSceneOptions o;
  o.people = "right 0.2 470: walk 3, walk-back 2, run 1";
  o.noise_sigma_gray = 0;
  auto scene = RenderCompositeScene(o, PlainPlate(o), kMocapDir);
  ASSERT_TRUE(scene.ok()) << scene.status().ToString();
  const std::vector<ActionSegment> segments = SegmentsOf(*scene, 1);
  ASSERT_EQ(segments.size(), 3u);
  EXPECT_EQ(segments[1].label, "walk-back");
  std::map<int64_t, BoxPx> by_frame;
  for (const CompositeGtBox& b : BoxesOf(*scene, 1)) by_frame[b.frame_index] = b.box;
  // Entering from the right the person walks left; walking back takes them right again; then they run left.
  EXPECT_LT(by_frame.at(segments[0].end_frame).CenterX() - by_frame.at(segments[0].end_frame - 25).CenterX(), -40.0);
  EXPECT_GT(by_frame.at(segments[1].end_frame).CenterX() - by_frame.at(segments[1].start_frame + 10).CenterX(), 30.0);
  EXPECT_LT(by_frame.at(segments[2].start_frame + 35).CenterX() - by_frame.at(segments[2].start_frame + 10).CenterX(),
            -30.0);
}

TEST(CompositeSceneTest, TwoPeopleCrossAndSwapSides) {
  SKIP_WITHOUT_MOCAP();
  const CompositeSceneOptions o = CrossingOptions();
  auto scene = RenderCompositeScene(o, PlainPlate(o), kMocapDir);
  ASSERT_TRUE(scene.ok()) << scene.status().ToString();
  std::map<int64_t, std::map<int, BoxPx>> by_frame;
  for (const CompositeGtBox& b : scene->boxes) by_frame[b.frame_index][b.id] = b.box;
  int overlapping = 0, first_order = 0, last_order = 0;
  for (const auto& [frame, boxes] : by_frame) {
    if (boxes.size() < 2) continue;
    const BoxPx &one = boxes.at(1), &two = boxes.at(2);
    if (IntersectionArea(one, two) > 0) ++overlapping;
    const int order = one.CenterX() < two.CenterX() ? 1 : -1;
    if (first_order == 0) first_order = order;
    last_order = order;
  }
  EXPECT_GT(overlapping, 3);
  EXPECT_EQ(first_order, 1);
  EXPECT_EQ(last_order, -1);
  // Person 1 (row 470) is nearer than person 2 (row 440), so it is drawn on top: in the frame
  // where the boxes overlap most, person 1's pixels look as when person 1 is alone (a person's
  // look and motion depend only on the seed and their id).
  int64_t best_frame = -1;
  double best_area = 0;
  for (const auto& [frame, boxes] : by_frame) {
    if (boxes.size() < 2) continue;
    const double area = IntersectionArea(boxes.at(1), boxes.at(2));
    if (area > best_area) {
      best_area = area;
      best_frame = frame;
    }
  }
  ASSERT_GE(best_frame, 0);
  CompositeSceneOptions alone_options = o;
  alone_options.people = o.people.substr(0, o.people.find(';'));
  auto alone = RenderCompositeScene(alone_options, PlainPlate(o), kMocapDir);
  ASSERT_TRUE(alone.ok()) << alone.status().ToString();
  ASSERT_LT(best_frame, static_cast<int64_t>(alone->frames.size()));
  const cv::Mat& single = alone->frames[best_frame];
  const cv::Mat& both = scene->frames[best_frame];
  cv::Mat diff_plate, diff_both, gray_plate, gray_both;
  cv::absdiff(single, PlainPlate(o), diff_plate);
  cv::cvtColor(diff_plate, gray_plate, cv::COLOR_BGR2GRAY);
  cv::absdiff(single, both, diff_both);
  cv::cvtColor(diff_both, gray_both, cv::COLOR_BGR2GRAY);
  const cv::Mat person1 = gray_plate > 12;
  const int person1_pixels = cv::countNonZero(person1);
  const int unchanged = cv::countNonZero(person1 & (gray_both <= 3));
  ASSERT_GT(person1_pixels, 500);
  EXPECT_GT(unchanged, 0.95 * person1_pixels) << "frame " << best_frame;
  // While the people overlap, person 2 is partly hidden: the two-person frame differs from
  // person 1 alone somewhere outside person 1's pixels.
  EXPECT_GT(cv::countNonZero(~person1 & (gray_both > 12)), 100);
}

TEST(CompositeSceneTest, DeterministicFromTheSeed) {
  SKIP_WITHOUT_MOCAP();
  CompositeSceneOptions o = CrossingOptions();
  o.people = "right 0.2 470: run 1.5";
  o.noise_sigma_gray = 2;  // The camera noise is seeded too.
  auto a = RenderCompositeScene(o, PlainPlate(o), kMocapDir);
  auto b = RenderCompositeScene(o, PlainPlate(o), kMocapDir);
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_EQ(a->frames.size(), b->frames.size());
  ASSERT_EQ(a->boxes.size(), b->boxes.size());
  for (size_t i = 0; i < a->boxes.size(); ++i) EXPECT_DOUBLE_EQ(a->boxes[i].box.x, b->boxes[i].box.x);
  for (size_t i = 0; i < a->frames.size(); i += 7) EXPECT_EQ(cv::norm(a->frames[i], b->frames[i], cv::NORM_INF), 0);
  // Another seed, streamed to a folder: other people, and the video holds every frame.
  o.seed += 1;
  const std::string dir = (std::filesystem::path(VIDX_BINARY_DIR) / "test_tmp" / "composite_stream").string();
  std::filesystem::remove_all(dir);
  auto c = RenderCompositeSceneToFolder(o, PlainPlate(o), kMocapDir, dir);
  ASSERT_TRUE(c.ok()) << c.status().ToString();
  EXPECT_TRUE(c->frames.empty());
  cv::VideoCapture video(dir + "/video.avi");
  ASSERT_TRUE(video.isOpened());
  const int64_t mid = std::min<int64_t>(a->frame_count, c->frame_count) / 2;
  cv::Mat frame, c_mid;
  int64_t frames = 0;
  for (; video.read(frame); ++frames) {
    if (frames == mid) c_mid = frame.clone();
  }
  EXPECT_EQ(frames, c->frame_count);
  ASSERT_FALSE(c_mid.empty());
  EXPECT_GT(cv::norm(a->frames[mid], c_mid, cv::NORM_L1), 1e5);
  EXPECT_TRUE(std::filesystem::exists(dir + "/gt_segments.csv"));
  std::filesystem::remove_all(dir);
}

TEST(CompositeSceneTest, DefaultSetIsValidAndCoversTheActions) {
  std::vector<std::string> names;
  const std::vector<CompositeSceneOptions> set = MakeDefaultCompositeSet(3, &names);
  ASSERT_EQ(set.size(), 4u);
  ASSERT_EQ(names.size(), 4u);
  std::map<std::string, int> labels;
  int people = 0;
  for (const CompositeSceneOptions& o : set) {
    EXPECT_TRUE(o.Validate().ok()) << o.Validate().ToString();
    auto parsed = ParseCompositePeople(o.people);
    ASSERT_TRUE(parsed.ok());
    EXPECT_GE(parsed->size(), 3u);
    people += static_cast<int>(parsed->size());
    bool left = false, right = false;
    for (const CompositePerson& p : *parsed) {
      (p.enter_from_left ? left : right) = true;
      for (const CompositeAction& a : p.actions) ++labels[a.label];
    }
    EXPECT_TRUE(left && right) << "people cross only if they come from both sides";
  }
  EXPECT_EQ(set[0].seed, 3001u);
  for (const char* label :
       {"walk", "run", "walk-back", "standing", "wave-right-hand", "wave-both-hands", "bow", "raise-up-both-hands"}) {
    EXPECT_GT(labels[label], 0) << label;
  }
  EXPECT_GE(people, 13);
}

TEST(CompositeSceneTest, WritesVideoTracksSegmentsAndMetadata) {
  SKIP_WITHOUT_MOCAP();
  const CompositeScene& scene = SingleWalker();
  const std::string dir = (std::filesystem::path(VIDX_BINARY_DIR) / "test_tmp" / "composite_write").string();
  std::filesystem::remove_all(dir);
  ASSERT_TRUE(WriteCompositeScene(scene, dir).ok());
  cv::VideoCapture video(dir + "/video.avi");
  ASSERT_TRUE(video.isOpened());
  int frames = 0;
  cv::Mat f;
  while (video.read(f)) ++frames;
  EXPECT_EQ(frames, static_cast<int>(scene.frames.size()));
  std::ifstream tracks(dir + "/gt_tracks.txt");
  std::string line;
  int lines = 0;
  std::getline(tracks, line);
  EXPECT_EQ(line.substr(0, line.find(',')), std::to_string(scene.boxes.front().frame_index + 1));
  for (++lines; std::getline(tracks, line);) ++lines;
  EXPECT_EQ(lines, static_cast<int>(scene.boxes.size()));
  std::ifstream segments(dir + "/gt_segments.csv");
  std::getline(segments, line);
  EXPECT_EQ(line, "track,label,start_frame,end_frame,start_ms,end_ms");
  std::getline(segments, line);
  // Segment frames are 0-based (as vidx export segments), track frames 1-based (MOTChallenge).
  const ActionSegment& first = scene.segments.front();
  EXPECT_EQ(line.substr(0, line.find(',', 7)), "1,walk," + std::to_string(first.start_frame));
  EXPECT_EQ(first.start_frame, scene.boxes.front().frame_index);
  std::ifstream json(dir + "/scene.json");
  const std::string text((std::istreambuf_iterator<char>(json)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("CC BY-NC 4.0"), std::string::npos);
  EXPECT_NE(text.find("dataset-"), std::string::npos);
  std::filesystem::remove_all(dir);
}

// A 320x240 scene of `people` without camera noise (fast to render).
CompositeSceneOptions SmallScene(const std::string& people) {
  CompositeSceneOptions o;
  o.image_width_px = 320;
  o.image_height_px = 240;
  o.far_row_px = 60;
  o.near_row_px = 240;
  o.far_height_px = 30;
  o.near_height_px = 70;
  o.people = people;
  o.noise_sigma_gray = 0;
  return o;
}

// Gestures play takes that visibly move: mocap-bandai's feminine wave takes
// raise the hand and hold it still for about 5 s (about 20 cm/s of body
// motion), and the elderly ones flap a raised hand (about 40 cm/s seen from
// the front), under gesture_min_motion_cm_s, so no seed picks them.
TEST(CompositeSceneTest, GesturesLoopTheMovingPartOfLivelyTakes) {
  SKIP_WITHOUT_MOCAP();
  CompositeSceneOptions o = SmallScene("left 0 200: walk 1.5, wave-right-hand 3, wave-both-hands 3, walk 1");
  int gestures = 0;
  for (uint64_t seed = 1; seed <= 4; ++seed) {
    o.seed = seed;
    auto scene = RenderCompositeScene(o, PlainPlate(o), kMocapDir);
    ASSERT_TRUE(scene.ok()) << scene.status().ToString();
    for (const CompositePiece& piece : scene->pieces) {
      if (piece.label.rfind("wave", 0) != 0) continue;
      ++gestures;
      EXPECT_EQ(piece.file.find("feminine"), std::string::npos) << "seed " << seed << ": " << piece.file;
      EXPECT_EQ(piece.file.find("elderly"), std::string::npos) << "seed " << seed << ": " << piece.file;
    }
  }
  EXPECT_GE(gestures, 8);
}

// exclude_files keeps a scene off the listed takes (an evaluation set's, when
// rendering scenes to train on); an unknown name is an error.
TEST(CompositeSceneTest, ExcludedTakesAreNeverPlayed) {
  SKIP_WITHOUT_MOCAP();
  CompositeSceneOptions o = SmallScene("left 0 200: walk 1.5, bow 2, walk 1");
  auto first = RenderCompositeScene(o, PlainPlate(o), kMocapDir);
  ASSERT_TRUE(first.ok()) << first.status().ToString();
  std::set<std::string> played;
  for (const CompositePiece& piece : first->pieces) played.insert(piece.file);
  ASSERT_GE(played.size(), 2u);
  for (const std::string& f : played) o.exclude_files += (o.exclude_files.empty() ? "" : ",") + f;
  auto second = RenderCompositeScene(o, PlainPlate(o), kMocapDir);
  ASSERT_TRUE(second.ok()) << second.status().ToString();
  for (const CompositePiece& piece : second->pieces) EXPECT_EQ(played.count(piece.file), 0u) << piece.file;
  o.exclude_files = "bvh/no-such-take.bvh";
  auto bad = RenderCompositeScene(o, PlainPlate(o), kMocapDir);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().code(), Status::Code::kNotFound);
  EXPECT_NE(bad.status().message().find("no-such-take"), std::string::npos);
}

}  // namespace
}  // namespace vidx
