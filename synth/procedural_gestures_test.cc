#include "synth/procedural_gestures.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "synth/mocap_dataset.h"

namespace vidx {
namespace {

// World positions of joint `name` over every frame of `m`.
std::vector<Eigen::Vector3d> Track(const BvhMotion& m, const std::string& name) {
  const int joint = m.FindJoint(name);
  std::vector<Eigen::Vector3d> out;
  for (int f = 0; f < m.frame_count(); ++f) out.push_back(ForwardKinematics(m, f).positions[joint]);
  return out;
}

double MaxY(const std::vector<Eigen::Vector3d>& p) {
  double y = -1e9;
  for (const Eigen::Vector3d& v : p) y = std::max(y, v.y());
  return y;
}

double MinY(const std::vector<Eigen::Vector3d>& p) {
  double y = 1e9;
  for (const Eigen::Vector3d& v : p) y = std::min(y, v.y());
  return y;
}

GestureParameters Steady(GestureKind kind) {
  GestureParameters p = SampleGestureParameters(kind, 5, 3);
  p.sway_cm = 0;
  return p;
}

TEST(ProceduralGesturesTest, NamesRoundTrip) {
  for (GestureKind k : AllGestureKinds()) {
    GestureKind parsed;
    ASSERT_TRUE(ParseGestureKind(GestureKindName(k), &parsed)) << GestureKindName(k);
    EXPECT_EQ(parsed, k);
  }
  GestureKind unused;
  EXPECT_FALSE(ParseGestureKind("walk", &unused));
}

// A one-hand wave raises the waving hand above the top of the head while the
// other hand stays below the hips' level plus a forearm (hanging).
TEST(ProceduralGesturesTest, OneHandWaveRaisesOnlyTheWavingHandAboveTheHead) {
  GestureParameters p = Steady(GestureKind::kWaveOneHand);
  p.arm_raise_deg = 150;
  p.left_hand = false;
  const BvhMotion m = MakeGestureMotion(GestureKind::kWaveOneHand, p, 2.0);
  const double head_top = MaxY(Track(m, "Head_End"));
  EXPECT_GT(MinY(Track(m, "Hand_R")), head_top);  // Up through the whole wave.
  EXPECT_LT(MaxY(Track(m, "Hand_L")), 100);       // Hanging: below the waist.
  // The hand moves: the wave's swing sweeps it sideways by at least 15 cm.
  double lo = 1e9, hi = -1e9;
  for (const Eigen::Vector3d& v : Track(m, "Hand_R")) lo = std::min(lo, v.x()), hi = std::max(hi, v.x());
  EXPECT_GT(hi - lo, 15);
}

// Left- and right-hand waves of the same performance are mirror images:
// every joint of one is the other's opposite joint reflected in x = 0.
TEST(ProceduralGesturesTest, LeftHandWaveMirrorsRightHandWave) {
  GestureParameters p = Steady(GestureKind::kWaveOneHand);
  p.left_hand = false;
  const BvhMotion right = MakeGestureMotion(GestureKind::kWaveOneHand, p, 1.5);
  p.left_hand = true;
  const BvhMotion left = MakeGestureMotion(GestureKind::kWaveOneHand, p, 1.5);
  for (const char* joint : {"Hand", "LowerArm", "UpperArm", "Foot"}) {
    const auto l = Track(left, std::string(joint) + "_L"), r = Track(right, std::string(joint) + "_R");
    ASSERT_EQ(l.size(), r.size());
    for (size_t f = 0; f < l.size(); ++f) {
      EXPECT_NEAR(l[f].x(), -r[f].x(), 1e-6) << joint << " frame " << f;
      EXPECT_NEAR(l[f].y(), r[f].y(), 1e-6) << joint << " frame " << f;
      EXPECT_NEAR(l[f].z(), r[f].z(), 1e-6) << joint << " frame " << f;
    }
  }
  EXPECT_GT(MaxY(Track(left, "Hand_L")), MaxY(Track(left, "Hand_R")) + 50);
}

TEST(ProceduralGesturesTest, BothHandsWaveAndRaiseLiftBothHandsAboveTheHead) {
  for (GestureKind kind : {GestureKind::kWaveBothHands, GestureKind::kRaiseBothArms}) {
    GestureParameters p = Steady(kind);
    p.arm_raise_deg = 150;  // Wave.
    p.amplitude_deg = 170;  // Raise: the arms' top elevation.
    if (kind == GestureKind::kWaveBothHands) p.amplitude_deg = 25;
    const BvhMotion m = MakeGestureMotion(kind, p, 3 * p.cycle_s);
    const double head_top = MaxY(Track(m, "Head_End"));
    EXPECT_GT(MaxY(Track(m, "Hand_L")), head_top) << GestureKindName(kind);
    EXPECT_GT(MaxY(Track(m, "Hand_R")), head_top) << GestureKindName(kind);
  }
  // A raise also lowers the arms again: the hands hang below the waist at rest.
  const GestureParameters raise = Steady(GestureKind::kRaiseBothArms);
  const BvhMotion m = MakeGestureMotion(GestureKind::kRaiseBothArms, raise, 2 * raise.cycle_s);
  EXPECT_LT(MinY(Track(m, "Hand_L")), 100);
}

// Standing gestures keep the feet planted; a bow brings the head down by
// much more than the knees' sink; a jump leaves the ground.
TEST(ProceduralGesturesTest, FeetStayPlantedExceptInAJumpAndABowBringsTheHeadDown) {
  for (GestureKind kind :
       {GestureKind::kWaveOneHand, GestureKind::kWaveBothHands, GestureKind::kRaiseBothArms, GestureKind::kBow}) {
    const GestureParameters p = Steady(kind);
    const BvhMotion m = MakeGestureMotion(kind, p, 3.0);
    const auto foot = Track(m, "Foot_L");
    for (const Eigen::Vector3d& v : foot) {
      EXPECT_LT((v - foot.front()).norm(), 0.5) << GestureKindName(kind);
      EXPECT_NEAR(v.y(), 7.0, 0.3) << GestureKindName(kind);
    }
  }
  GestureParameters bow = Steady(GestureKind::kBow);
  bow.bend_deg = 70;
  const auto head = Track(MakeGestureMotion(GestureKind::kBow, bow, bow.cycle_s), "Head_End");
  EXPECT_GT(MaxY(head) - MinY(head), 30 + bow.knee_bend_cm);
  double forward = 0;
  for (const Eigen::Vector3d& v : head) forward = std::max(forward, v.z());
  EXPECT_GT(forward, 35);  // The head goes out over the toes.

  GestureParameters jack = Steady(GestureKind::kJump);
  jack.leg_spread_cm = 30;
  jack.flight_cm = 10;
  jack.amplitude_deg = 170;
  jack.plane_deg = 0;
  const BvhMotion m = MakeGestureMotion(GestureKind::kJump, jack, 2 * jack.cycle_s, 60);
  const auto foot = Track(m, "Foot_L");
  EXPECT_GT(MaxY(foot) - MinY(foot), 5);  // Off the ground in flight.
  double lo = 1e9, hi = -1e9;
  for (const Eigen::Vector3d& v : foot) lo = std::min(lo, v.x()), hi = std::max(hi, v.x());
  EXPECT_NEAR(hi - lo, 30, 1.5);  // Closed and open stance.
  EXPECT_GT(MaxY(Track(m, "Hand_R")), MaxY(Track(m, "Head_End")));
}

TEST(ProceduralGesturesTest, ParametersAreDeterministicAndVary) {
  for (GestureKind kind : AllGestureKinds()) {
    const GestureParameters a = SampleGestureParameters(kind, 11, 4), b = SampleGestureParameters(kind, 11, 4);
    EXPECT_EQ(a.cycle_s, b.cycle_s);
    EXPECT_EQ(a.amplitude_deg, b.amplitude_deg);
    EXPECT_NE(a.cycle_s, SampleGestureParameters(kind, 12, 4).cycle_s) << GestureKindName(kind);
  }
  // Over many performers both hands wave, and tempos spread over the range.
  int left = 0;
  double fastest = 1e9, slowest = 0;
  for (int performer = 0; performer < 60; ++performer) {
    const GestureParameters p = SampleGestureParameters(GestureKind::kWaveOneHand, 100 + performer, performer);
    left += p.left_hand ? 1 : 0;
    fastest = std::min(fastest, p.cycle_s);
    slowest = std::max(slowest, p.cycle_s);
  }
  EXPECT_GT(left, 15);
  EXPECT_LT(left, 45);
  EXPECT_GT(slowest / fastest, 1.6);
}

// Renderings are seen from the front (the in-place rule), stay in place, and
// the same options give the same pixels.
TEST(ProceduralGesturesTest, RenderedClipIsFrontalInPlaceAndDeterministic) {
  MocapDatasetOptions options;
  options.fps = 10;
  options.max_seconds = 2;
  const MocapClip a = RenderGestureClip(GestureKind::kWaveBothHands, 2, 0, options).value();
  const MocapClip b = RenderGestureClip(GestureKind::kWaveBothHands, 2, 0, options).value();
  EXPECT_EQ(a.label, "wave-both-hands");
  EXPECT_EQ(a.group, "performer-2");
  EXPECT_EQ(a.view, "in-place-front");
  ASSERT_EQ(a.frames.size(), 21u);
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (size_t i = 0; i < a.frames.size(); ++i) EXPECT_EQ(cv::norm(a.frames[i], b.frames[i], cv::NORM_L1), 0) << i;
  const double h = a.figure_height_px;
  double lo = 1e9, hi = -1e9;
  for (const BoxPx& box : a.boxes) {
    const double foot_x = box.x + 0.5 * box.w;
    lo = std::min(lo, foot_x), hi = std::max(hi, foot_x);
  }
  EXPECT_LT((hi - lo) / h, 0.25);
}

}  // namespace
}  // namespace vidx
