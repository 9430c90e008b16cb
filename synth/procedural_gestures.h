// Procedural stationary gestures for the default action model: waving one
// hand, waving both hands, raising both arms, bowing and jumping in place,
// built as a BvhMotion on the procedural skeleton (synth/procedural_skeleton.h,
// joint names as mocap-bandai), so FigureRenderer draws them unchanged.
//
// Beyond the thesis (its actions all travel, §4.3.1): the everyday actions a
// footage search asks for, defined by motion as mocap-bandai's takes are
// (wave-right-hand, wave-both-hands, raise-up-both-hands, bow) and
// Weizmann's (wave1, wave2, bend, jack). The person stands in place (feet
// planted, legs solved by inverse kinematics) and moves the arms and torso
// on a cycle; every performance draws its tempo, amplitude, arm plane,
// handedness and stance from its seed, with a per-performer bias shared by
// all gestures of that performer.
//
// Coordinates: centimetres, Y up, the person faces +Z, their left is +X.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/status.h"
#include "synth/bvh.h"
#include "synth/mocap_dataset.h"

namespace vidx {

enum class GestureKind { kWaveOneHand, kWaveBothHands, kRaiseBothArms, kBow, kJump };

// "wave-one-hand", "wave-both-hands", "raise-up-both-hands", "bow", "jump".
const char* GestureKindName(GestureKind kind);
// Parses a name of GestureKindName; false if unknown.
bool ParseGestureKind(const std::string& name, GestureKind* kind);
// Every GestureKind, in enum order.
std::vector<GestureKind> AllGestureKinds();

// Parameters of one performance (SampleGestureParameters draws them).
struct GestureParameters {
  double cycle_s = 1.0;        // One cycle: a wave back and forth, a raise and lower, a bow, a jump, s.
  double phase = 0;            // Cycle phase at time 0, cycles [0, 1).
  double arm_raise_deg = 140;  // Wave: mean elevation of the waving upper arm from hanging (180 = straight up).
  double amplitude_deg = 30;   // Wave: half-range of the arm's swing; raise / jump: arm elevation at the top.
  double elbow_share = 0.5;    // Wave: share of the swing made at the elbow (0 = the whole arm swings).
  double plane_deg = 0;        // Arm plane, degrees from sideways (0) towards forwards (90).
  double hold_fraction = 0.2;  // Raise / bow: share of the cycle held at the top (arms up, torso down).
  double bend_deg = 70;        // Bow: forward bend of the torso at the bottom.
  double arm_follow = 0.3;     // Bow: share of the torso's pitch the hanging arms follow (0 = straight down).
  double knee_bend_cm = 4;     // Bow / jump: how far the hips sink by bending the knees at the bottom, cm.
  double leg_spread_cm = 30;   // Jump: extra sideways foot spread at the jack's open position (0 = plain jump), cm.
  double flight_cm = 8;        // Jump: peak rise of the hips in flight, cm.
  double stance_cm = 12;       // Lateral distance of each ankle from the body's midline, cm.
  double sway_cm = 1;          // Slow side-to-side sway of the hips, cm.
  double rest_arm_deg = 8;     // Elevation of an arm not in use (hanging, a little out).
  bool left_hand = false;      // Wave one hand: the left hand (else the right).
};

// Draws one performance of `kind` from `seed`; `performer` adds a per-person
// bias (tempo, amplitude, stance) shared by all gestures of that performer.
GestureParameters SampleGestureParameters(GestureKind kind, uint64_t seed, int performer);

// Builds `duration_s` of motion at `fps` (VIDX_CHECK: duration_s > 0, fps > 0, cycle_s > 0).
BvhMotion MakeGestureMotion(GestureKind kind, const GestureParameters& params, double duration_s, double fps = 30);

// Renders one performance as MocapDatasetOptions' RenderProceduralClip does
// for gaits (same naming, seeds, cameras and appearance), but seen by the
// in-place rule: from the front (options.render's view offsets apply).
// Label = GestureKindName(kind), group = "performer-N".
StatusOr<MocapClip> RenderGestureClip(GestureKind kind, int performer, int take, const MocapDatasetOptions& options,
                                      const std::vector<cv::Mat>& plates = {});

}  // namespace vidx
