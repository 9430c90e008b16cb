// Procedural motion for the thesis's actions that the mocap lacks (§4.3.1:
// Skip, Line-walk, Hop, March, Side-walk, Side-skip; plus Walk for reference
// and Run, for models made without any mocap),
// built as a BvhMotion on a simple Y-up skeleton whose joint names match
// mocap-bandai, so FigureRenderer draws it unchanged.
//
// How: each action is a contact schedule per foot over one cycle (when each
// foot is planted), a hips trajectory (steady travel plus a bounce or a
// flight arc) and upper-body angles. A planted ankle stays where it landed
// (no foot sliding); a swinging ankle moves to its next plant on a lifted
// arc. Hip and knee angles come from two-link inverse kinematics of each leg
// (knee forward), the ankle keeps the foot flat in stance.
//
// Coordinates: centimetres, Y up, the person faces +Z, their left is +X.
// Forward actions travel along +Z, side actions along +X (to the left).
// Cycle durations default to the ranges of the thesis's Table 4.1.
//
// Run (the thesis's Run: Table 4.1 gives 0.70-0.93 s a cycle; the rest from
// running biomechanics): each foot is in stance 32% of a 0.64-0.86 s cycle,
// so both feet are off the ground twice a cycle (flight); stride 2.0-3.3 m
// per cycle, slower cadences with shorter strides and lower heels (a jog);
// the stance foot lands flat ahead of the hips and rolls onto its toes behind
// them (the toes stay put: no sliding); the swinging heel rises high behind
// the body before the knee drives forward; elbows bent about 90 degrees swing
// forward and back; the spine leans forward about 9 degrees; the hips are
// lowest at mid-stance and highest in flight.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/status.h"
#include "synth/bvh.h"

namespace vidx {

enum class GaitKind { kWalk, kMarch, kLineWalk, kHop, kSkip, kSideWalk, kSideSkip, kRun, kWalkBack };

// "walk", "march", "line-walk", "hop", "skip", "side-walk", "side-skip", "run",
// "walk-back" (walking backwards: a forward walk reversed in time, shorter steps).
const char* GaitKindName(GaitKind kind);
// Parses a name of GaitKindName; false if unknown.
bool ParseGaitKind(const std::string& name, GaitKind* kind);
// Every GaitKind, in enum order.
std::vector<GaitKind> AllGaitKinds();

// Parameters of one performance. Zero fields take the action's default
// (drawn from `seed` within the thesis's ranges by SampleGaitParameters).
struct GaitParameters {
  double cycle_s = 0;        // One full cycle (two steps; one hop for hop), s (Table 4.1).
  double stride_cm = 0;      // Travel per cycle, cm.
  double lift_cm = 0;        // Peak ankle lift of a swinging foot, cm.
  double flight_cm = 0;      // Peak hips rise in flight (hop, skip, side-skip, run), cm.
  double arm_swing_deg = 0;  // Shoulder swing amplitude, degrees.
  double arm_raise_deg = 0;  // Shoulder abduction (arms out), degrees.
  double lean_deg = 0;       // Forward lean of the spine, degrees.
  double swing_delay = 0;    // Run only: exponent d of the swing foot's travel clock s^d (1 = plain
                             // ease; larger keeps the heel behind the body longer). Unused by the others.
};

// Draws the parameters of one performance of `kind` from `seed`; `performer`
// adds a per-person bias (pace, arm use) shared by all actions of that performer.
GaitParameters SampleGaitParameters(GaitKind kind, uint64_t seed, int performer);

// The default (middle of the range) parameters of `kind`.
GaitParameters DefaultGaitParameters(GaitKind kind);

// Builds `duration_s` of motion at `fps` (VIDX_CHECK: duration_s > 0, fps > 0).
// Non-positive fields of `params` take DefaultGaitParameters(kind).
BvhMotion MakeGaitMotion(GaitKind kind, const GaitParameters& params, double duration_s, double fps = 30);

// BVH text of a motion (any BvhMotion), readable by ParseBvh.
std::string WriteBvh(const BvhMotion& motion);

}  // namespace vidx
