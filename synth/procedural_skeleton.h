// Building blocks shared by the procedural gaits (procedural_motion.cc) and
// the procedural gestures (procedural_gestures.cc): the Y-up skeleton whose
// joint names match mocap-bandai, its leg lengths, the two-link inverse
// kinematics of a leg, the seeding of their random streams, and the lookup of
// a gait or gesture by name.
// Coordinates: centimetres, Y up, the person faces +Z, their left is +X.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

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

// SplitMix64's finaliser: a well-spread 64-bit value from `x`, for the seeds
// of the per-performer and per-take random streams.
inline uint64_t ProceduralMix(uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

// Sets *kind to the one of `all` that `name_of` calls `name` and returns
// true; false (and *kind unchanged) when none is called so.
template <typename Kind, typename NameOf>
bool ParseProceduralKind(const std::string& name, const std::vector<Kind>& all, NameOf name_of, Kind* kind) {
  for (Kind k : all) {
    if (name == name_of(k)) {
      *kind = k;
      return true;
    }
  }
  return false;
}

}  // namespace vidx
