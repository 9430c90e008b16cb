#include "synth/bvh.h"

#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace vidx {
namespace {

// Hips (root, 6 channels, non-zero OFFSET), Chest (ZXY), Head (no channels),
// Arm (XYZ order), Leg (one channel), each with an End Site.
const char* kSmallBvh = R"(HIERARCHY
ROOT Hips
{
  OFFSET 100 0 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT Chest
  {
    OFFSET 0 10 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    JOINT Head
    {
      OFFSET 0 6 0
      CHANNELS 0
      End Site
      {
        OFFSET 0 3 0
      }
    }
    JOINT Arm
    {
      OFFSET 5 0 0
      CHANNELS 3 Xrotation Yrotation Zrotation
      End Site
      {
        OFFSET 4 0 0
      }
    }
  }
  JOINT Leg
  {
    OFFSET 0 -8 0
    CHANNELS 1 Xrotation
    End Site
    {
      OFFSET 0 -9 0
    }
  }
}
MOTION
Frames: 3
Frame Time: 0.04
1 2 3 0 0 0  0 0 0  0 0 0  0
0 0 0 0 0 90  90 0 0  0 0 -90  90
0 0 0 0 0 0  90 90 0  0 0 0  0
)";

void ExpectNear(const Eigen::Vector3d& actual, const Eigen::Vector3d& expected, const char* what) {
  EXPECT_NEAR(actual.x(), expected.x(), 1e-9) << what;
  EXPECT_NEAR(actual.y(), expected.y(), 1e-9) << what;
  EXPECT_NEAR(actual.z(), expected.z(), 1e-9) << what;
}

TEST(BvhTest, ParsesHierarchyChannelsAndFrames) {
  StatusOr<BvhMotion> parsed = ParseBvh(kSmallBvh, "small.bvh");
  ASSERT_TRUE(parsed.ok()) << parsed.status().ToString();
  const BvhMotion& m = *parsed;
  ASSERT_EQ(m.joints.size(), 8u);  // 5 joints + 3 end sites.
  EXPECT_EQ(m.channel_count, 13);
  EXPECT_EQ(m.frame_count(), 3);
  EXPECT_NEAR(m.frame_time_s, 0.04, 1e-12);
  EXPECT_NEAR(m.fps(), 25.0, 1e-9);
  EXPECT_EQ(m.joints[0].name, "Hips");
  EXPECT_EQ(m.joints[3].name, "Head_End");
  EXPECT_TRUE(m.joints[3].end_site);
  const int arm = m.FindJoint("Arm");
  ASSERT_EQ(arm, 4);
  EXPECT_EQ(m.joints[arm].parent, 1);
  EXPECT_EQ(m.joints[arm].first_channel, 9);
  ASSERT_EQ(m.joints[arm].channels.size(), 3u);
  EXPECT_EQ(m.joints[arm].channels[0], BvhChannel::kXrotation);
  EXPECT_EQ(m.joints[arm].channels[2], BvhChannel::kZrotation);
  EXPECT_EQ(m.joints[1].channels[0], BvhChannel::kZrotation);
  EXPECT_EQ(m.FindJoint("Leg"), 6);
  EXPECT_EQ(m.joints[6].first_channel, 12);
  EXPECT_EQ(m.FindJoint("Nope"), -1);
  ExpectNear(m.joints[0].offset, {100, 0, 0}, "root offset");
}

TEST(BvhTest, ForwardKinematicsTranslationOnly) {
  const BvhMotion m = ParseBvh(kSmallBvh, "small.bvh").value();
  const BvhPose p = ForwardKinematics(m, 0);
  ExpectNear(p.positions[0], {1, 2, 3}, "hips (channels replace OFFSET)");
  ExpectNear(p.positions[1], {1, 12, 3}, "chest");
  ExpectNear(p.positions[3], {1, 21, 3}, "head end");
  ExpectNear(p.positions[5], {10, 12, 3}, "arm end");
  ExpectNear(p.positions[7], {1, -15, 3}, "leg end");
  const BvhPose added = ForwardKinematics(m, 0, BvhPositionMode::kAddToOffset);
  ExpectNear(added.positions[0], {101, 2, 3}, "hips (channels added to OFFSET)");
  ExpectNear(added.positions[5], {110, 12, 3}, "arm end (added)");
}

TEST(BvhTest, ForwardKinematicsRotatedParent) {
  const BvhMotion m = ParseBvh(kSmallBvh, "small.bvh").value();
  // Frame 1: hips Ry(90) (x -> -z, z -> x), chest Rz(90), arm Rz(-90), leg Rx(90).
  const BvhPose p = ForwardKinematics(m, 1);
  ExpectNear(p.positions[1], {0, 10, 0}, "chest");
  // Head: chest + Ry90*Rz90*(0,6,0) = chest + Ry90*(-6,0,0) = (0,10,6).
  ExpectNear(p.positions[2], {0, 10, 6}, "head");
  // Arm: chest + Ry90*Rz90*(5,0,0) = chest + Ry90*(0,5,0) = (0,15,0).
  ExpectNear(p.positions[4], {0, 15, 0}, "arm");
  // Arm end: orientation Ry90*Rz90*Rz(-90) = Ry90, so + Ry90*(4,0,0) = (0,0,-4).
  ExpectNear(p.positions[5], {0, 15, -4}, "arm end");
  // Leg end: leg + Ry90*Rx90*(0,-9,0) = (0,-8,0) + Ry90*(0,0,-9) = (-9,-8,0).
  ExpectNear(p.positions[7], {-9, -8, 0}, "leg end");
  const Eigen::Matrix3d ry90 = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  EXPECT_LT((p.orientations[4] - ry90).norm(), 1e-9);
}

TEST(BvhTest, RotationChannelsComposeInFileOrder) {
  const BvhMotion m = ParseBvh(kSmallBvh, "small.bvh").value();
  // Frame 2: chest "Zrotation Xrotation Yrotation" = 90 90 0, so R = Rz90 * Rx90:
  // head = chest + Rz90*Rx90*(0,6,0) = chest + Rz90*(0,0,6) = (0,10,6).
  // (The other order, Rx90*Rz90, would give (-6,10,0).)
  const BvhPose p = ForwardKinematics(m, 2);
  ExpectNear(p.positions[2], {0, 10, 6}, "head");
  ExpectNear(p.positions[3], {0, 10, 9}, "head end");
}

// Damaged copies of kSmallBvh: each is Corrupt, naming the file, the line
// where it can and what is wrong.
TEST(BvhTest, DamagedFilesAreCorruptAndSayWhere) {
  struct Case {
    std::string source;
    std::string from;  // kSmallBvh's first `from` ...
    std::string to;    // ... replaced by `to`; or the text cut off at `from` when `cut`.
    bool cut;
    std::vector<std::string> expected;  // Parts of the message.
  };
  const std::vector<Case> cases = {
      {"cut.bvh", "MOTION", "", true, {"cut.bvh:", "expected MOTION"}},
      // The last value of the second frame row (line 43) dropped.
      {"short.bvh",
       "0 0 0 0 0 90  90 0 0  0 0 -90  90",
       "0 0 0 0 0 90  90 0 0  0 0 -90",
       false,
       {"short.bvh:43:", "has 12 values", "13 channels"}},
      {"chan.bvh",
       "CHANNELS 3 Xrotation Yrotation Zrotation",
       "CHANNELS 4 Xrotation Yrotation Zrotation",
       false,
       {"chan.bvh:23:", "'Arm' declares 4 channels"}},
      {"few.bvh", "Frames: 3", "Frames: 4", false, {"ends after 3 frame rows"}},
  };
  for (const Case& c : cases) {
    std::string text = kSmallBvh;
    const size_t at = text.find(c.from);
    ASSERT_NE(at, std::string::npos) << c.from;
    if (c.cut) {
      text.resize(at);
    } else {
      text.replace(at, c.from.size(), c.to);
    }
    const StatusOr<BvhMotion> parsed = ParseBvh(text, c.source);
    ASSERT_FALSE(parsed.ok()) << c.source;
    EXPECT_EQ(parsed.status().code(), Status::Code::kCorrupt) << c.source;
    for (const std::string& part : c.expected) {
      EXPECT_NE(parsed.status().message().find(part), std::string::npos) << parsed.status().message();
    }
  }
}

TEST(BvhTest, UnreadableFileIsIoError) {
  StatusOr<BvhMotion> parsed = ReadBvhFile("/nonexistent/take.bvh");
  ASSERT_FALSE(parsed.ok());
  EXPECT_EQ(parsed.status().code(), Status::Code::kIoError);
  EXPECT_NE(parsed.status().message().find("/nonexistent/take.bvh"), std::string::npos);
}

TEST(BvhTest, ParsesEveryMocapBandaiTake) {
  const std::filesystem::path dir = std::filesystem::path(VIDX_SHARED_DATA_DIR) / "mocap-bandai" / "bvh";
  if (!std::filesystem::is_directory(dir)) GTEST_SKIP() << "mocap-bandai not found at " << dir;
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".bvh") continue;
    StatusOr<BvhMotion> parsed = ReadBvhFile(entry.path().string());
    ASSERT_TRUE(parsed.ok()) << parsed.status().ToString();
    const BvhMotion& m = *parsed;
    EXPECT_EQ(m.channel_count, 22 * 6) << entry.path();
    EXPECT_NEAR(m.fps(), 30.0, 0.01) << entry.path();
    ASSERT_GT(m.frame_count(), 0) << entry.path();
    // Forward kinematics keeps bone lengths (thigh 39.08 cm, shin 40.99 cm in
    // every take), the head stays above the hips and the hips above the toes.
    const BvhPose pose = ForwardKinematics(m, 0);
    const auto at = [&](const char* name) { return pose.positions[m.FindJoint(name)]; };
    EXPECT_NEAR((at("LowerLeg_L") - at("UpperLeg_L")).norm(), 39.08, 0.05) << entry.path();
    EXPECT_NEAR((at("Foot_R") - at("LowerLeg_R")).norm(), 40.99, 0.05) << entry.path();
    EXPECT_GT(at("Head").y() - at("Hips").y(), 20) << entry.path();
    EXPECT_GT(at("Hips").y() - std::min(at("Toes_L").y(), at("Toes_R").y()), 50) << entry.path();
    ++files;
  }
  EXPECT_EQ(files, 255);
}

}  // namespace
}  // namespace vidx
