#include "analytics/place_query.h"

#include <gtest/gtest.h>

#include "testing/temp_dir.h"

namespace vidx {
namespace {

// A person 100 px tall walking straight down x = `x` from y = 100 to y = 500
// at 40 px/s, starting at `start_s`, seen 10 times a second.
Track WalkDown(int64_t id, double start_s, double x, bool up = false) {
  Track t;
  t.local_id = id;
  t.kind = kTrackKindPedestrian;
  for (int i = 0; i <= 100; ++i) {
    TrackPoint p;
    p.frame_index = static_cast<int64_t>(start_s * 10) + i;
    p.timestamp_ms = p.frame_index * 100.0;
    const double y = up ? 500 - 4.0 * i : 100 + 4.0 * i;
    p.box = {x - 20, y - 100, 40, 100};
    t.points.push_back(p);
  }
  return t;
}

class PlaceQueryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto db = IndexDb::Open(dir_.File("vidx.db"));
    ASSERT_TRUE(db.ok()) << db.status().ToString();
    db_ = std::move(*db);
    VideoIndexData d;
    d.info.path = "/videos/door.mp4";
    d.info.fingerprint = "f";
    d.info.fps = 10;
    d.info.width = 640;
    d.info.height = 600;
    d.info.duration_ms = 60000;
    d.tracks = {WalkDown(1, 0, 100), WalkDown(2, 5, 200), WalkDown(3, 35, 300, true), WalkDown(4, 40, 600)};
    ActionSegment seg;
    seg.label = "walk";
    for (int64_t id : {1, 4}) {
      seg.track_local_id = id;
      seg.start_ms = id == 1 ? 0 : 40000;
      seg.end_ms = seg.start_ms + 10000;
      d.segments.push_back(seg);
    }
    ASSERT_TRUE(db_->StoreVideo(d).ok());
    auto places = ParsePlacesGeoJson(R"({"type": "FeatureCollection", "features": [
      {"type": "Feature", "properties": {"name": "door", "directions": ["in", "out"]},
       "geometry": {"type": "LineString", "coordinates": [[400, 300], [0, 300]]}},
      {"type": "Feature", "properties": {"name": "hall"},
       "geometry": {"type": "Polygon", "coordinates": [[[0, 200], [400, 200], [400, 400], [0, 400], [0, 200]]]}}]})",
                                     "zones.geojson");
    ASSERT_TRUE(places.ok()) << places.status().ToString();
    places_ = *places;
  }

  testing::TempDir dir_{"place_query"};
  std::unique_ptr<IndexDb> db_;
  PlaceSet places_;
};

TEST_F(PlaceQueryTest, CountsCrossingsAndVisitsPerBucket) {
  PlaceQuery q;
  q.bucket_s = 30;
  auto r = QueryPlaces(db_.get(), places_, q);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->tracks, 4);
  EXPECT_LT(r->path_points, 4 * 10);  // Straight walks keep few points.
  ASSERT_EQ(r->lines.size(), 2u);
  // Down across a line drawn right to left: from its right to its left ("out").
  EXPECT_EQ(r->lines[0].forward, 0);
  EXPECT_EQ(r->lines[0].backward, 2);
  EXPECT_EQ(r->lines[1].forward, 1);  // Track 3 walks up; track 4 passes beyond the line's end.
  EXPECT_EQ(r->lines[1].backward, 0);
  ASSERT_EQ(r->zones.size(), 2u);
  EXPECT_EQ(r->zones[0].entries, 2);
  EXPECT_EQ(r->zones[0].exits, 2);
  EXPECT_EQ(r->zones[0].present, 2);
  // From 10 px inside to 10 px outside: 200 px at 40 px/s.
  EXPECT_NEAR(r->zones[0].dwell.mean_s, 5.0, 0.1);
  EXPECT_NEAR(r->zones[0].dwell.p90_s, 5.0, 0.1);
  EXPECT_EQ(r->zones[1].entries, 1);
  EXPECT_NEAR(r->zones[0].mean_inside, 10.0 / 30, 0.01);
}

TEST_F(PlaceQueryTest, TracksStoredWithoutPathsGiveTheSameAnswers) {
  auto before = QueryPlaces(db_.get(), places_, {});
  ASSERT_TRUE(db_->database()->Exec("DELETE FROM track_paths").ok());
  auto after = QueryPlaces(db_.get(), places_, {});
  ASSERT_TRUE(before.ok() && after.ok());
  EXPECT_EQ(before->zones[0].entries, after->zones[0].entries);
  EXPECT_EQ(before->lines[0].forward, after->lines[0].forward);
  EXPECT_NEAR(before->zones[0].dwell.mean_s, after->zones[0].dwell.mean_s, 1e-3);
}

TEST_F(PlaceQueryTest, SegmentsInAZoneAndClearErrors) {
  auto segments = db_->SearchSegments({});
  ASSERT_TRUE(segments.ok());
  ASSERT_EQ(segments->size(), 2u);
  auto in_hall = SegmentsInZone(db_.get(), places_, "hall", *segments, {});
  ASSERT_TRUE(in_hall.ok()) << in_hall.status().ToString();
  ASSERT_EQ(in_hall->size(), 1u);
  EXPECT_EQ((*in_hall)[0].track_local_id, 1);
  auto missing = SegmentsInZone(db_.get(), places_, "door", *segments, {});
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.status().message().find("zones: hall"), std::string::npos);

  PlaceSet ground = places_;
  ground.units = PlaceUnits::kGroundM;
  auto no_camera = QueryPlaces(db_.get(), ground, {});
  ASSERT_FALSE(no_camera.ok());
  EXPECT_NE(no_camera.status().message().find("without a camera"), std::string::npos);
  PlaceQuery tiny;
  tiny.bucket_s = 1e-5;
  EXPECT_FALSE(QueryPlaces(db_.get(), places_, tiny).ok());
}

TEST(ParseDuration, ReadsUnits) {
  EXPECT_DOUBLE_EQ(*ParseDurationSeconds("90"), 90);
  EXPECT_DOUBLE_EQ(*ParseDurationSeconds("15min"), 900);
  EXPECT_DOUBLE_EQ(*ParseDurationSeconds("1h"), 3600);
  EXPECT_DOUBLE_EQ(*ParseDurationSeconds("2.5s"), 2.5);
  for (const char* bad : {"", "h", "-1", "0", "1 h", "nan", "1d", " 5"})
    EXPECT_FALSE(ParseDurationSeconds(bad).ok()) << bad;
}

}  // namespace
}  // namespace vidx
