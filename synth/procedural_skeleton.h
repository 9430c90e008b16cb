// Building blocks shared by the procedural gaits (procedural_motion.cc) and
// the procedural gestures (procedural_gestures.cc): the Y-up skeleton whose
// joint names match mocap-bandai, its leg lengths, and the two-link inverse
// kinematics of a leg. Coordinates: centimetres, Y up, the person faces +Z,
// their left is +X.
#pragma once

#include <Eigen/Core>

#include "synth/bvh.h"

namespace vidx {

// Thigh and shin lengths, hip joints relative to Hips (half width, drop),
// ankle height of a flat foot, cm.
constexpr double kProceduralThighCm = 42, kProceduralShinCm = 42;
constexpr double kProceduralHipHalfWidthCm = 8, kProceduralHipDropCm = 4;
constexpr double kProceduralAnkleHeightCm = 7;
// Legs never stretch fully (the knee keeps a little bend).
constexpr double kProceduralMaxReachCm = 0.995 * (kProceduralThighCm + kProceduralShinCm);

// The skeleton (joints in depth-first order, channels assigned, no frames):
// Hips (root, positions + ZXY rotations), Spine, Chest, Neck, Head,
// Shoulder/UpperArm/LowerArm/Hand _L and _R (arms hang along -Y), and
// UpperLeg/LowerLeg/Foot/Toes _L and _R. Rotation channels are Z, X, Y: a
// joint's local rotation is Rz Rx Ry.
BvhMotion MakeProceduralSkeleton(double fps);

// Hip (z = roll, x = pitch), knee (x) and ankle (x) channel angles, degrees,
// that put the ankle at `ankle_from_hip` (relative to the hip joint, Hips not
// rotated), knee forward, with the foot's world pitch `toe_down_deg`.
struct ProceduralLegAngles {
  double hip_z, hip_x, knee_x, ankle_x;
};
ProceduralLegAngles SolveProceduralLeg(const Eigen::Vector3d& ankle_from_hip, double toe_down_deg);

}  // namespace vidx
