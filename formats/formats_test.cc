// Every format round-trips: written, then read, gives the same boxes and
// segments (ELAN: segments only, KW18: boxes only).
#include <cmath>

#include <gtest/gtest.h>

#include "formats/annotation.h"
#include "formats/cvat_xml.h"
#include "formats/elan.h"
#include "formats/geojson.h"
#include "formats/kw18.h"

namespace vidx {
namespace {

TrackPoint Point(int64_t frame, double x, double y, double w, double h) {
  TrackPoint p;
  p.frame_index = frame;
  p.timestamp_ms = frame * 40.0;
  p.box = BoxPx{x, y, w, h};
  return p;
}

ActionSegment Segment(int64_t track, const std::string& label, int64_t start, int64_t end) {
  ActionSegment s;
  s.track_local_id = track;
  s.label = label;
  s.start_frame = start;
  s.end_frame = end;
  s.start_ms = start * 40.0;
  s.end_ms = end * 40.0;
  return s;
}

// Two people: track 1 seen in frames 10..19 and 25..29 (a gap of 5 frames)
// with boxes that are not round numbers; track 4 seen in 0..7. Segments: a
// walk over track 1's gap, a run starting inside the gap... every case the
// CVAT writer must mark with outside keyframes.
VideoAnnotation Sample() {
  VideoAnnotation a;
  a.video = "/data/cam1/clip.avi";
  a.width = 768;
  a.height = 576;
  a.frame_count = 40;
  a.fps = 25;
  Track t1;
  t1.local_id = 1;
  t1.kind = kTrackKindPedestrian;
  for (int64_t f = 10; f < 20; ++f)
    t1.points.push_back(Point(f, 100.1 + f * 1.37, 200.0 / 3 + f, 31.7, 80.25 + 0.01 * f));
  for (int64_t f = 25; f < 30; ++f) t1.points.push_back(Point(f, 140 + f * 0.1, 90 + std::sqrt(2.0) * f, 33, 81));
  Track t4;
  t4.local_id = 4;
  t4.kind = kTrackKindPedestrian;
  for (int64_t f = 0; f < 8; ++f) {
    TrackPoint p = Point(f, 500 - 3.3 * f, 300, 40.5, 99.9);
    p.world_x_m = 1.5 + 0.1 * f;
    p.world_y_m = -2.25 + 0.05 * f;
    t4.points.push_back(p);
  }
  a.tracks = {t1, t4};
  a.segments = {Segment(1, "walk", 10, 16), Segment(1, "bend", 18, 21), Segment(1, "run", 23, 29),
                Segment(4, "wave-one-hand", 0, 7)};
  return a;
}

void ExpectSameBoxes(const VideoAnnotation& want, const VideoAnnotation& got) {
  ASSERT_EQ(want.tracks.size(), got.tracks.size());
  for (size_t i = 0; i < want.tracks.size(); ++i) {
    const Track& w = want.tracks[i];
    const Track& g = got.tracks[i];
    EXPECT_EQ(w.local_id, g.local_id);
    ASSERT_EQ(w.points.size(), g.points.size()) << "track " << w.local_id;
    for (size_t k = 0; k < w.points.size(); ++k) {
      EXPECT_EQ(w.points[k].frame_index, g.points[k].frame_index);
      // x + w then (x + w) - x: exact up to one rounding of the right edge.
      EXPECT_NEAR(w.points[k].box.x, g.points[k].box.x, 1e-9);
      EXPECT_NEAR(w.points[k].box.y, g.points[k].box.y, 1e-9);
      EXPECT_NEAR(w.points[k].box.w, g.points[k].box.w, 1e-9);
      EXPECT_NEAR(w.points[k].box.h, g.points[k].box.h, 1e-9);
    }
  }
}

void ExpectSameSegments(const VideoAnnotation& want, const VideoAnnotation& got) {
  ASSERT_EQ(want.segments.size(), got.segments.size());
  for (size_t i = 0; i < want.segments.size(); ++i) {
    EXPECT_EQ(want.segments[i].track_local_id, got.segments[i].track_local_id) << i;
    EXPECT_EQ(want.segments[i].label, got.segments[i].label) << i;
    EXPECT_EQ(want.segments[i].start_frame, got.segments[i].start_frame) << i;
    EXPECT_EQ(want.segments[i].end_frame, got.segments[i].end_frame) << i;
  }
}

TEST(Formats, SampleIsValid) { EXPECT_TRUE(ValidateAnnotation(Sample(), "sample").ok()); }

TEST(Formats, CvatXmlRoundTripsBoxesAndSegments) {
  const VideoAnnotation a = Sample();
  auto xml = FormatCvatXml(a);
  ASSERT_TRUE(xml.ok()) << xml.status().message();
  auto back = ParseCvatXml(*xml, "test.xml");
  ASSERT_TRUE(back.ok()) << back.status().message();
  ExpectSameBoxes(a, *back);
  ExpectSameSegments(a, *back);
  EXPECT_EQ(back->width, 768);
  EXPECT_EQ(back->height, 576);
  EXPECT_EQ(back->frame_count, 40);
  EXPECT_EQ(back->video, "clip.avi");
  EXPECT_EQ(back->tracks[0].kind, kTrackKindPedestrian);
}

TEST(Formats, CvatXmlRefusesTheNoActionLabel) {
  VideoAnnotation a = Sample();
  a.segments[0].label = kCvatNoAction;
  EXPECT_EQ(FormatCvatXml(a).status().code(), Status::Code::kInvalidArgument);
}

TEST(Formats, Kw18RoundTripsBoxesAndTimes) {
  const VideoAnnotation a = Sample();
  auto text = FormatKw18(a);
  ASSERT_TRUE(text.ok()) << text.status().message();
  auto back = ParseKw18(*text, "test.kw18");
  ASSERT_TRUE(back.ok()) << back.status().message();
  ExpectSameBoxes(a, *back);
  EXPECT_DOUBLE_EQ(back->tracks[1].points[3].timestamp_ms, 120.0);
}

TEST(Formats, GeoJsonRoundTripsBoxesSegmentsAndGroundPositions) {
  VideoAnnotation a = Sample();
  a.camera = "estimated";
  auto text = FormatGeoJsonTrajectories(a);
  ASSERT_TRUE(text.ok()) << text.status().message();
  EXPECT_NE(text->find("\"ground_m\""), std::string::npos);
  EXPECT_NE(text->find("\"image_px\""), std::string::npos);  // Track 1 has no ground positions.
  auto back = ParseGeoJsonTrajectories(*text, "test.geojson");
  ASSERT_TRUE(back.ok()) << back.status().message();
  ExpectSameBoxes(a, *back);
  ExpectSameSegments(a, *back);
  EXPECT_EQ(back->camera, "estimated");
  ASSERT_TRUE(back->tracks[1].points[2].world_x_m.has_value());
  EXPECT_DOUBLE_EQ(*back->tracks[1].points[2].world_x_m, 1.5 + 0.1 * 2);
  EXPECT_FALSE(back->tracks[0].points[0].world_x_m.has_value());
}

TEST(Formats, ElanRoundTripsSegments) {
  for (double fps : {25.0, 29.97, 7.5}) {
    const VideoAnnotation a = Sample();
    auto text = FormatElan(a, fps);
    ASSERT_TRUE(text.ok()) << text.status().message();
    auto back = ParseElan(*text, fps, "test.eaf");
    ASSERT_TRUE(back.ok()) << back.status().message();
    ExpectSameSegments(a, *back);
    EXPECT_TRUE(back->tracks.empty());
  }
}

TEST(Formats, ElanNeedsTheFrameRate) {
  EXPECT_FALSE(FormatElan(Sample(), 0).ok());
  EXPECT_FALSE(ParseElan("<ANNOTATION_DOCUMENT/>", 0, "x.eaf").ok());
}

TEST(Formats, ElanRefusesTiersThatNameNoPerson) {
  const std::string eaf = R"(<?xml version="1.0" encoding="UTF-8"?>
<ANNOTATION_DOCUMENT FORMAT="3.0" VERSION="3.0">
 <HEADER MEDIA_FILE="" TIME_UNITS="milliseconds"/>
 <TIME_ORDER><TIME_SLOT TIME_SLOT_ID="ts1" TIME_VALUE="0"/><TIME_SLOT TIME_SLOT_ID="ts2" TIME_VALUE="800"/></TIME_ORDER>
 <TIER LINGUISTIC_TYPE_REF="default" TIER_ID="gestures">
  <ANNOTATION><ALIGNABLE_ANNOTATION ANNOTATION_ID="a1" TIME_SLOT_REF1="ts1" TIME_SLOT_REF2="ts2">
   <ANNOTATION_VALUE>wave</ANNOTATION_VALUE></ALIGNABLE_ANNOTATION></ANNOTATION>
 </TIER>
</ANNOTATION_DOCUMENT>)";
  auto read = ParseElan(eaf, 25, "g.eaf");
  ASSERT_FALSE(read.ok());
  EXPECT_NE(read.status().message().find("person N"), std::string::npos) << read.status().message();
  std::string person = eaf;
  person.replace(person.find("gestures"), 8, "person 3");
  auto ok = ParseElan(person, 25, "p.eaf");
  ASSERT_TRUE(ok.ok()) << ok.status().message();
  ASSERT_EQ(ok->segments.size(), 1u);
  EXPECT_EQ(ok->segments[0].track_local_id, 3);
  EXPECT_EQ(ok->segments[0].start_frame, 0);
  EXPECT_EQ(ok->segments[0].end_frame, 19);  // [0 ms, 800 ms) at 25 fps.
}

TEST(Formats, Kw18ReadsForeignFilesAndRefusesBadLines) {
  // VIAME numbers tracks from 0: every id shifts by one.
  const std::string kw18 =
      "# comment\n0 2 5 0 0 0 0 0 0 10 20 30 60 800 0 0 0 0.2\n0 2 6 0 0 0 0 0 0 11 20 31 60 800 0 0 0 0.24\n"
      "7 1 5 0 0 0 0 0 0 100 20 130 60 1200 0 0 0 0.2\n";
  auto read = ParseKw18(kw18, "v.kw18");
  ASSERT_TRUE(read.ok()) << read.status().message();
  ASSERT_EQ(read->tracks.size(), 2u);
  EXPECT_EQ(read->tracks[0].local_id, 1);
  EXPECT_EQ(read->tracks[1].local_id, 8);
  EXPECT_DOUBLE_EQ(read->tracks[0].points[1].box.x, 11);
  EXPECT_DOUBLE_EQ(read->tracks[0].points[1].box.w, 20);
  EXPECT_DOUBLE_EQ(read->tracks[0].points[1].timestamp_ms, 240);
  for (const std::string bad :
       {"1 1 5 0 0 0 0 0 0 10 20\n", "1 1 5 0 0 0 0 0 0 10 20 5 60 0 0 0 0 0\n",
        "1 1 x 0 0 0 0 0 0 10 20 30 60 0 0 0 0 0\n", "1 1 5 0 0 0 0 0 0 nan 20 30 60 0 0 0 0 0\n",
        "1 1 5 0 0 0 0 0 0 10 20 30 60 0 0 0 0 0\n1 1 5 0 0 0 0 0 0 10 20 30 60 0 0 0 0 0\n"}) {
    auto r = ParseKw18(bad, "bad.kw18");
    EXPECT_EQ(r.status().code(), Status::Code::kCorrupt) << bad;
  }
}

TEST(Formats, GeoJsonRefusesWhatIsNotATrajectoryCollection) {
  for (
      const std::string bad :
      {"[]", R"({"type":"Feature"})", R"({"type":"FeatureCollection","features":[{"properties":{"track":1}}]})",
       R"({"type":"FeatureCollection","features":[{"properties":{"track":1,"frames":[1,2],"boxes":[[1,2,3,4]]}}]})",
       R"({"type":"FeatureCollection","features":[{"properties":{"track":1,"frames":[1],"boxes":[[1,2,-3,4]]}}]})",
       R"({"type":"FeatureCollection","features":[{"properties":{"track":1,"frames":[1e300],"boxes":[[1,2,3,4]]}}]})"}) {
    auto r = ParseGeoJsonTrajectories(bad, "bad.geojson");
    EXPECT_EQ(r.status().code(), Status::Code::kCorrupt) << bad;
  }
}

TEST(Formats, ValidationNamesTheProblem) {
  VideoAnnotation a = Sample();
  a.segments.push_back(Segment(1, "walk", 15, 17));  // Overlaps "walk" 10..16.
  auto s = ValidateAnnotation(a, "f");
  EXPECT_NE(s.message().find("overlap"), std::string::npos) << s.message();
  a = Sample();
  a.segments.push_back(Segment(9, "walk", 1, 2));
  EXPECT_NE(ValidateAnnotation(a, "f").message().find("no such track"), std::string::npos);
  a = Sample();
  a.tracks[0].points[3].box.w = NAN;
  EXPECT_FALSE(ValidateAnnotation(a, "f").ok());
}

TEST(Formats, FormatOfPathFollowsTheExtension) {
  EXPECT_EQ(AnnotationFormatOf("a/b.XML"), AnnotationFormat::kCvatXml);
  EXPECT_EQ(AnnotationFormatOf("t.kw18"), AnnotationFormat::kKw18);
  EXPECT_EQ(AnnotationFormatOf("t.geojson"), AnnotationFormat::kGeoJson);
  EXPECT_EQ(AnnotationFormatOf("t.eaf"), AnnotationFormat::kElan);
  EXPECT_EQ(AnnotationFormatOf("gt.txt"), AnnotationFormat::kNone);
  EXPECT_EQ(ReadAnnotationFile("gt.txt").status().code(), Status::Code::kInvalidArgument);
}

}  // namespace
}  // namespace vidx
