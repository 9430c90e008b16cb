#include "synth/procedural_motion.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "synth/figure_renderer.h"
#include "synth/mocap_dataset.h"

namespace vidx {
namespace {

TEST(ProceduralMotionTest, NamesRoundTrip) {
  for (GaitKind k : AllGaitKinds()) {
    GaitKind parsed;
    ASSERT_TRUE(ParseGaitKind(GaitKindName(k), &parsed)) << GaitKindName(k);
    EXPECT_EQ(parsed, k);
  }
  GaitKind unused;
  EXPECT_FALSE(ParseGaitKind("moonwalk", &unused));
}

TEST(ProceduralMotionTest, WrittenBvhParsesBackToTheSameMotion) {
  const BvhMotion m = MakeGaitMotion(GaitKind::kSkip, GaitParameters(), 1.0);
  StatusOr<BvhMotion> parsed = ParseBvh(WriteBvh(m), "written");
  ASSERT_TRUE(parsed.ok()) << parsed.status().ToString();
  ASSERT_EQ(parsed->joints.size(), m.joints.size());
  EXPECT_EQ(parsed->channel_count, m.channel_count);
  EXPECT_EQ(parsed->frame_count(), 31);
  const BvhPose a = ForwardKinematics(m, 17), b = ForwardKinematics(*parsed, 17);
  for (size_t j = 0; j < a.positions.size(); ++j) EXPECT_LT((a.positions[j] - b.positions[j]).norm(), 1e-3) << j;
}

// Planted feet do not slide: while an ankle is at ground height its position
// stays put, and the legs reach their targets (ankle on the ground at contact).
TEST(ProceduralMotionTest, PlantedFeetStayPutAndTouchTheGround) {
  for (GaitKind kind : {GaitKind::kWalk, GaitKind::kMarch, GaitKind::kSideWalk, GaitKind::kHop}) {
    const BvhMotion m = MakeGaitMotion(kind, GaitParameters(), 3.0, 60);
    const int foot = m.FindJoint("Foot_R");
    double min_y = 1e9, max_slide = 0;
    int planted = 0;
    for (int f = 1; f < m.frame_count(); ++f) {
      const Eigen::Vector3d p0 = ForwardKinematics(m, f - 1).positions[foot];
      const Eigen::Vector3d p1 = ForwardKinematics(m, f).positions[foot];
      min_y = std::min(min_y, p1.y());
      if (p0.y() < 7.3 && p1.y() < 7.3) {
        ++planted;
        max_slide = std::max(max_slide, (p1 - p0).norm());
      }
    }
    EXPECT_NEAR(min_y, 7.0, 0.3) << GaitKindName(kind);  // Ankle height of a flat foot.
    EXPECT_GT(planted, 40) << GaitKindName(kind);        // Some 0.7 s or more of stance.
    EXPECT_LT(max_slide, 0.4) << GaitKindName(kind);     // cm per 1/60 s (the hips move ~2 cm).
  }
}

TEST(ProceduralMotionTest, TravelSpeedAndDirectionFollowTheParameters) {
  GaitParameters p;
  p.cycle_s = 1.2;
  p.stride_cm = 120;
  const BvhMotion walk = MakeGaitMotion(GaitKind::kWalk, p, 2.4);
  const int hips = walk.FindJoint("Hips");
  const Eigen::Vector3d d =
      ForwardKinematics(walk, walk.frame_count() - 1).positions[hips] - ForwardKinematics(walk, 0).positions[hips];
  EXPECT_NEAR(d.z(), 240.0, 1e-6);  // Two cycles of 120 cm along +Z.
  EXPECT_NEAR(d.x(), 0.0, 1e-6);
  const BvhMotion side = MakeGaitMotion(GaitKind::kSideSkip, p, 2.4);
  const Eigen::Vector3d s =
      ForwardKinematics(side, side.frame_count() - 1).positions[hips] - ForwardKinematics(side, 0).positions[hips];
  EXPECT_NEAR(s.x(), 240.0, 1e-6);  // To the person's left.
}

// Walking backwards is a forward walk reversed in time: the hips travel
// along -Z while the toes still point to +Z, frame by frame the walk's pose.
TEST(ProceduralMotionTest, WalkBackTravelsBackwardsFacingForwards) {
  GaitParameters p;
  p.cycle_s = 1.2;
  p.stride_cm = 90;
  const BvhMotion back = MakeGaitMotion(GaitKind::kWalkBack, p, 2.4);
  const int hips = back.FindJoint("Hips"), foot = back.FindJoint("Foot_L"), toes = back.FindJoint("Toes_L");
  const int last = back.frame_count() - 1;
  const BvhPose first_pose = ForwardKinematics(back, 0), last_pose = ForwardKinematics(back, last);
  EXPECT_NEAR(last_pose.positions[hips].z() - first_pose.positions[hips].z(), -180.0, 1e-6);
  for (int f = 0; f <= last; f += 6) {
    const BvhPose pose = ForwardKinematics(back, f);
    EXPECT_GT(pose.positions[toes].z(), pose.positions[foot].z()) << "frame " << f;  // Facing +Z.
  }
}

TEST(ProceduralMotionTest, SampledCyclesStayInTheThesisRanges) {
  // Table 4.1: hop 0.70-1.67 s, side-skip 0.57-0.93 s.
  for (uint64_t seed = 0; seed < 50; ++seed) {
    const GaitParameters hop = SampleGaitParameters(GaitKind::kHop, seed, static_cast<int>(seed % 7));
    EXPECT_GE(hop.cycle_s, 0.70);
    EXPECT_LE(hop.cycle_s, 1.67);
    const GaitParameters side = SampleGaitParameters(GaitKind::kSideSkip, seed, 3);
    EXPECT_GE(side.cycle_s, 0.57);
    EXPECT_LE(side.cycle_s, 0.93);
  }
  EXPECT_NE(SampleGaitParameters(GaitKind::kSkip, 1, 0).cycle_s, SampleGaitParameters(GaitKind::kSkip, 1, 1).cycle_s);
}

TEST(ProceduralMotionTest, FlightGaitsLeaveTheGround) {
  for (GaitKind kind : {GaitKind::kHop, GaitKind::kSkip, GaitKind::kSideSkip}) {
    const BvhMotion m = MakeGaitMotion(kind, GaitParameters(), 3.0, 60);
    int airborne = 0;
    for (int f = 0; f < m.frame_count(); ++f) {
      const BvhPose pose = ForwardKinematics(m, f);
      const double lowest =
          std::min(pose.positions[m.FindJoint("Foot_L")].y(), pose.positions[m.FindJoint("Foot_R")].y());
      airborne += lowest > 9.0;
    }
    EXPECT_GT(airborne, 10) << GaitKindName(kind);
  }
  const BvhMotion walk = MakeGaitMotion(GaitKind::kWalk, GaitParameters(), 3.0, 60);
  for (int f = 0; f < walk.frame_count(); ++f) {
    const BvhPose pose = ForwardKinematics(walk, f);
    EXPECT_LT(std::min(pose.positions[walk.FindJoint("Foot_L")].y(), pose.positions[walk.FindJoint("Foot_R")].y()), 7.5)
        << "walking keeps a foot down, frame " << f;
  }
}

// The run: flight phases, stance per foot about a third of the cycle, the
// toes planted without sliding while the heel rolls up, ground speed and
// cycle in range, the heel high behind the body in swing, elbows bent.
TEST(ProceduralMotionTest, RunHasFlightPlantedToesAndRunningShape) {
  for (int performer = 0; performer < 6; ++performer) {
    const GaitParameters params = SampleGaitParameters(GaitKind::kRun, 40 + performer, performer);
    EXPECT_GE(params.cycle_s, 0.6);
    EXPECT_LE(params.cycle_s, 0.9);
    EXPECT_GE(params.stride_cm, 200.0);
    EXPECT_LE(params.stride_cm, 350.0);
    EXPECT_GE(params.lift_cm, 25.0);
    EXPECT_GE(params.lean_deg, 5.0);
    EXPECT_LE(params.lean_deg, 15.0);
    constexpr double kFps = 120, kSeconds = 3;
    const BvhMotion m = MakeGaitMotion(GaitKind::kRun, params, kSeconds, kFps);
    const int hips = m.FindJoint("Hips");
    const int toes[2] = {m.FindJoint("Toes_L"), m.FindJoint("Toes_R")};
    const int ankles[2] = {m.FindJoint("Foot_L"), m.FindJoint("Foot_R")};
    const int upper_arm = m.FindJoint("LowerArm_L"), shoulder = m.FindJoint("UpperArm_L"), hand = m.FindJoint("Hand_L");
    int flight = 0, stance[2] = {0, 0};
    double max_slide = 0, heel_behind_cm = 0, min_elbow = 180, max_elbow = 0;
    BvhPose previous = ForwardKinematics(m, 0);
    for (int f = 1; f < m.frame_count(); ++f) {
      const BvhPose pose = ForwardKinematics(m, f);
      bool airborne = true;
      for (int side = 0; side < 2; ++side) {
        const Eigen::Vector3d toe = pose.positions[toes[side]], toe0 = previous.positions[toes[side]];
        if (toe.y() < 0.1) {
          airborne = false;
          ++stance[side];
          if (toe0.y() < 0.1) max_slide = std::max(max_slide, (toe - toe0).norm());
        }
        const Eigen::Vector3d ankle = pose.positions[ankles[side]];
        if (ankle.z() < pose.positions[hips].z() - 15) heel_behind_cm = std::max(heel_behind_cm, ankle.y());
      }
      flight += airborne;
      const Eigen::Vector3d upper = pose.positions[upper_arm] - pose.positions[shoulder];
      const Eigen::Vector3d fore = pose.positions[hand] - pose.positions[upper_arm];
      const double elbow = std::acos(upper.normalized().dot(fore.normalized())) * 180 / 3.14159265358979;
      min_elbow = std::min(min_elbow, elbow);
      max_elbow = std::max(max_elbow, elbow);
      previous = pose;
    }
    const double frames = m.frame_count() - 1;
    const double travel =
        ForwardKinematics(m, m.frame_count() - 1).positions[hips].z() - ForwardKinematics(m, 0).positions[hips].z();
    const std::string who = "performer " + std::to_string(performer);
    EXPECT_GT(flight / frames, 0.25) << who;  // Two flights of 18% of the cycle each.
    EXPECT_LT(flight / frames, 0.45) << who;
    for (int side = 0; side < 2; ++side) {
      EXPECT_GT(stance[side] / frames, 0.28) << who;
      EXPECT_LT(stance[side] / frames, 0.40) << who;
    }
    EXPECT_LT(max_slide, 0.2) << who;            // cm per 1/120 s; the hips move ~3 cm.
    EXPECT_GT(travel / kSeconds, 250.0) << who;  // Ground speed, cm/s.
    EXPECT_LT(travel / kSeconds, 450.0) << who;
    EXPECT_GT(heel_behind_cm, 30.0) << who;  // Ankle this high while behind the hips (a jog's ~35 cm).
    EXPECT_GT(min_elbow, 80.0) << who;       // Elbow flexion, degrees.
    EXPECT_LT(max_elbow, 125.0) << who;
  }
}

TEST(ProceduralMotionTest, RendersWithTheThesisViews) {
  MocapDatasetOptions options;
  options.max_seconds = 1.0;
  const MocapClip skip = RenderProceduralClip(GaitKind::kSkip, 2, 0, options).value();
  EXPECT_EQ(skip.label, "skip");
  EXPECT_EQ(skip.group, "performer-2");
  EXPECT_EQ(skip.view, "side");
  EXPECT_EQ(skip.frames.size(), 26u);
  const MocapClip side = RenderProceduralClip(GaitKind::kSideSkip, 2, 0, options).value();
  EXPECT_EQ(side.view, "front");
  for (const BoxPx& b : skip.boxes) {
    EXPECT_GT(b.h, 70);
    EXPECT_LT(b.h, 95);
  }
}

}  // namespace
}  // namespace vidx
