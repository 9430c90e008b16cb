#include "tracker/tracker_options.h"

#include <set>
#include <string>

#include <gtest/gtest.h>

#include "core/options.h"

namespace vidx {
namespace {

TEST(TrackerOptionsTest, DefaultsAreValid) { EXPECT_TRUE(TrackerOptions{}.Validate().ok()); }

TEST(TrackerOptionsTest, BadFieldIsNamedWithItsDottedName) {
  TrackerOptions options;
  options.background.fluctuation_temporal_quantile = 1.5;
  const Status status = options.Validate();
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("tracker.background.fluctuation_temporal_quantile"), std::string::npos)
      << status.message();
  options = TrackerOptions{};
  options.blob.connectivity = 6;
  EXPECT_NE(options.Validate().message().find("tracker.blob.connectivity"), std::string::npos);
}

TEST(TrackerOptionsTest, VisitsEveryGroup) {
  TrackerOptions options;
  std::set<std::string> names;
  ForEachOption(options, [&](const std::string& name, auto&, const char*) { names.insert(name); });
  EXPECT_TRUE(names.count("background.training_period_s"));
  EXPECT_TRUE(names.count("blob.min_area_person_area"));
  EXPECT_TRUE(names.count("blob_graph.velocity_half_life_s"));
  EXPECT_TRUE(names.count("min_track_s"));
}

}  // namespace
}  // namespace vidx

namespace vidx {
namespace {

TEST(TrackerOptionsTest, VehicleOptionsAreValidAndOfKindVehicle) {
  const TrackerOptions options = VehicleTrackerOptions();
  EXPECT_TRUE(options.Validate().ok()) << options.Validate().ToString();
  EXPECT_EQ(options.pedestrian.kind, ObjectKind::kVehicle);
  EXPECT_DOUBLE_EQ(options.pedestrian.object_width_m, 1.8);
}

}  // namespace
}  // namespace vidx
