#include "tracker/camera.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

namespace vidx {
namespace {

const char* kTsai = R"(<?xml version="1.0" encoding="UTF-8"?>
<Camera name="View_001">
	<Geometry width="768" height="576" ncx="7.9500000000e+02" nfx="7.5200000000e+02" dx="4.8500000000e-03" dy="4.6500000000e-03" dpx="5.1273271277e-03" dpy="4.6500000000e-03"/>
	<Intrinsic focal="5.5549183034e+00" kappa1="5.1113043639e-03" cx="3.2422149053e+02" cy="2.8256650051e+02" sx="1.0937855397e+00"/>
	<Extrinsic tx="8.2873214225e+02" ty="-3.1754796051e+03" tz="3.5469298547e+04" rx="2.0405458695e+00" ry="-8.9337703748e-01" rz="-4.3056124791e-01"/>
 </Camera>)";

TEST(CameraTest, HeightTiltGeometry) {
  HeightTiltCamera spec;  // 6 m, 30 deg, f = 300 px, 320 x 240.
  const Camera camera = Camera::FromHeightTilt(spec);
  // The optical axis meets the ground 6 / tan(30 deg) = 10.392 m ahead: the image centre.
  Eigen::Vector2d pixel;
  ASSERT_TRUE(camera.WorldToImage({0, 6 / std::tan(M_PI / 6), 0}, &pixel));
  EXPECT_NEAR(pixel.x(), 160, 1e-9);
  EXPECT_NEAR(pixel.y(), 120, 1e-9);
  Eigen::Vector2d ground;
  ASSERT_TRUE(camera.ImageToGround({200, 180}, &ground));
  ASSERT_TRUE(camera.WorldToImage({ground.x(), ground.y(), 0}, &pixel));
  EXPECT_NEAR(pixel.x(), 200, 1e-9);
  EXPECT_NEAR(pixel.y(), 180, 1e-9);
  // Above the horizon there is no ground.
  EXPECT_FALSE(camera.ImageToGround({160, -200}, &ground));
}

TEST(CameraTest, TsaiCalibrationOfPetsView001MatchesAnnotatedPeople) {
  auto camera = Camera::FromTsaiXml(kTsai, "View_001.xml");
  ASSERT_TRUE(camera.ok()) << camera.status().ToString();
  EXPECT_EQ(camera->width_px(), 768);
  EXPECT_EQ(camera->height_px(), 576);
  // Ground truth boxes of frame 1 (gt.txt): left, top, width, height. A 1.75 m
  // person standing on each box's bottom centre projects to about its height.
  const double boxes[2][4] = {{499, 158, 31.03, 75.17}, {258, 219, 32.913, 88.702}};
  for (const auto& b : boxes) {
    const Eigen::Vector2d foot(b[0] + b[2] / 2, b[1] + b[3]);
    const auto expected = camera->ExpectedBoxAtFoot(foot, 1.75, 0.7);
    ASSERT_TRUE(expected.has_value());
    EXPECT_NEAR(expected->h, b[3], 0.05 * b[3]);
    EXPECT_NEAR(expected->Bottom(), foot.y(), 1e-6);
    // Round trip through the ground plane, distortion included.
    Eigen::Vector2d ground, back;
    ASSERT_TRUE(camera->ImageToGround(foot, &ground));
    ASSERT_TRUE(camera->WorldToImage({ground.x(), ground.y(), 0}, &back));
    EXPECT_NEAR((back - foot).norm(), 0, 1e-6);
  }
}

TEST(CameraTest, TsaiErrorsNameSourceElementAndAttribute) {
  std::string text = kTsai;
  text.replace(text.find("focal=\"5.5549183034e+00\""), 24, "focal=\"abc\"");
  auto camera = Camera::FromTsaiXml(text, "bad.xml");
  ASSERT_FALSE(camera.ok());
  EXPECT_NE(camera.status().message().find("bad.xml"), std::string::npos);
  EXPECT_NE(camera.status().message().find("<Intrinsic>"), std::string::npos);
  EXPECT_NE(camera.status().message().find("'focal'"), std::string::npos);

  std::string missing = kTsai;
  missing.replace(missing.find("kappa1="), 7, "kappaX=");
  camera = Camera::FromTsaiXml(missing, "m.xml");
  ASSERT_FALSE(camera.ok());
  EXPECT_NE(camera.status().message().find("'kappa1'"), std::string::npos);

  camera = Camera::FromTsaiXml("<Camera></Camera>", "empty.xml");
  ASSERT_FALSE(camera.ok());
  EXPECT_NE(camera.status().message().find("<Geometry>"), std::string::npos);
}

// Replaces the value of attribute `name` in the PETS calibration.
std::string WithAttribute(const std::string& name, const std::string& value) {
  std::string text = kTsai;
  const size_t at = text.find(" " + name + "=\"") + name.size() + 3;
  text.replace(at, text.find('"', at) - at, value);
  return text;
}

TEST(CameraTest, TsaiRefusesValuesOutOfPhysicalRange) {
  for (const auto& [name, value] : std::vector<std::pair<std::string, std::string>>{{"kappa1", "1e30"},
                                                                                    {"focal", "1e-300"},
                                                                                    {"tz", "1e308"},
                                                                                    {"dpx", "-1"},
                                                                                    {"sx", "0"},
                                                                                    {"cx", "1e12"},
                                                                                    {"rx", "1e300"},
                                                                                    {"width", "100000"},
                                                                                    {"kappa1", "nan"},
                                                                                    {"ty", "inf"}}) {
    auto camera = Camera::FromTsaiXml(WithAttribute(name, value), "hostile.xml");
    ASSERT_FALSE(camera.ok()) << name << "=" << value;
    EXPECT_NE(camera.status().message().find("'" + name + "'"), std::string::npos)
        << name << ": " << camera.status().message();
  }
  EXPECT_TRUE(Camera::FromTsaiXml(WithAttribute("kappa1", "-5e-3"), "ok.xml").ok());
}

TEST(CameraTest, TsaiMalformedTagsAndRawBytes) {
  EXPECT_FALSE(Camera::FromTsaiXml("<Geometry width=\"768", "cut.xml").ok());
  std::string raw = WithAttribute("focal", std::string("\x1b[31m\xff", 6));
  auto camera = Camera::FromTsaiXml(raw, "raw.xml");
  ASSERT_FALSE(camera.ok());
  EXPECT_EQ(camera.status().message().find('\x1b'), std::string::npos) << camera.status().message();
  // A long attribute value does not recurse per byte (a regex would).
  std::string huge = WithAttribute("focal", std::string(1 << 20, '1'));
  EXPECT_FALSE(Camera::FromTsaiXml(huge, "huge.xml").ok());
}

TEST(CameraTest, ReadsTheSharedCalibrationFileWhenPresent) {
  const std::string path = std::string(VIDX_SHARED_DATA_DIR) + "/pets09-s2l1/calibration/View_001.xml";
  std::ifstream in(path);
  if (!in) GTEST_SKIP() << "shared data absent: " << path;
  std::stringstream text;
  text << in.rdbuf();
  auto camera = Camera::FromTsaiXml(text.str(), path);
  ASSERT_TRUE(camera.ok()) << camera.status().ToString();
  EXPECT_EQ(camera->width_px(), 768);
}

}  // namespace
}  // namespace vidx
