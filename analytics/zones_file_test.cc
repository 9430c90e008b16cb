#include "analytics/zones_file.h"

#include <gtest/gtest.h>

namespace vidx {
namespace {

constexpr const char* kGood = R"({"type": "FeatureCollection", "units": "px", "features": [
  {"type": "Feature", "properties": {"name": "door", "directions": ["in", "out"]},
   "geometry": {"type": "LineString", "coordinates": [[0, 100], [200, 100]]}},
  {"type": "Feature", "properties": {"name": "square"},
   "geometry": {"type": "Polygon", "coordinates": [[[0, 0], [10, 0], [10, 10], [0, 10], [0, 0]]]}}]})";

TEST(ZonesFile, ReadsLinesAndPolygons) {
  auto set = ParsePlacesGeoJson(kGood, "zones.geojson");
  ASSERT_TRUE(set.ok()) << set.status().ToString();
  EXPECT_EQ(set->units, PlaceUnits::kImagePx);
  ASSERT_EQ(set->Lines().size(), 1u);
  ASSERT_EQ(set->Zones().size(), 1u);
  EXPECT_EQ(set->Lines()[0]->forward, "in");
  EXPECT_EQ(set->Zones()[0]->points.size(), 4u);  // The closing vertex is dropped.
  EXPECT_EQ(set->Find("square"), set->Zones()[0]);
}

void ExpectBad(const std::string& text, const std::string& fragment) {
  auto set = ParsePlacesGeoJson(text, "z.geojson");
  ASSERT_FALSE(set.ok()) << text;
  EXPECT_NE(set.status().message().find(fragment), std::string::npos) << set.status().message();
  EXPECT_NE(set.status().message().find("z.geojson"), std::string::npos);
}

std::string One(const std::string& props, const std::string& geometry, const std::string& top = "") {
  return R"({"type": "FeatureCollection",)" + top + R"( "features": [{"type": "Feature", "properties": )" + props +
         R"(, "geometry": )" + geometry + "}]}";
}

TEST(ZonesFile, RefusesBadFilesWithTheReason) {
  const std::string line = R"({"type": "LineString", "coordinates": [[0, 0], [1, 1]]})";
  ExpectBad("{", "z.geojson");
  ExpectBad(R"({"type": "Feature"})", "FeatureCollection");
  ExpectBad(R"({"type": "FeatureCollection", "features": []})", "no features");
  ExpectBad(One("{}", line), "name");
  ExpectBad(One(R"({"name": ""})", line), "blank");
  ExpectBad(One(R"({"name": "a"})", R"({"type": "Point", "coordinates": [0, 0]})"), "not supported");
  ExpectBad(One(R"({"name": "a"})", R"({"type": "LineString", "coordinates": [[0, 0]]})"), "at least 2");
  ExpectBad(One(R"({"name": "a"})", R"({"type": "Polygon", "coordinates": [[[0, 0], [1, 1], [2, 2], [0, 0]]]})"),
            "no area");
  ExpectBad(
      One(R"({"name": "a"})", R"({"type": "Polygon", "coordinates": [[[0,0],[1,0],[0,1]], [[0,0],[1,0],[0,1]]]})"),
      "holes");
  ExpectBad(One(R"({"name": "a"})", R"({"type": "LineString", "coordinates": [[0, 0], [1e9, 1]]})"), "out of range");
  ExpectBad(One(R"({"name": "a"})", R"({"type": "LineString", "coordinates": [[0, 0], ["x", 1]]})"), "position");
  ExpectBad(One(R"({"name": "a", "directions": ["in"]})", line), "directions");
  ExpectBad(One(R"({"name": "a"})", line, R"( "units": "ft",)"), "units");
  std::string many = R"({"type": "LineString", "coordinates": [)";
  for (int i = 0; i < 10001; ++i) many += std::string(i ? "," : "") + "[" + std::to_string(i) + ", 0]";
  ExpectBad(One(R"({"name": "a"})", many + "]}"), "more than 10000");
  const std::string two = R"({"type": "FeatureCollection", "features": [
    {"type": "Feature", "properties": {"name": "a"}, "geometry": )" +
                          line + R"(},
    {"type": "Feature", "properties": {"name": "a"}, "geometry": )" +
                          line + "}]}";
  ExpectBad(two, "unique");
}

TEST(ZonesFile, ReadsGroundMetres) {
  auto set = ParsePlacesGeoJson(
      One(R"({"name": "a"})", R"({"type": "LineString", "coordinates": [[-1.5, 0], [1.5, 0]]})", R"( "units": "m",)"),
      "z");
  ASSERT_TRUE(set.ok());
  EXPECT_EQ(set->units, PlaceUnits::kGroundM);
}

}  // namespace
}  // namespace vidx
