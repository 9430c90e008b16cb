// Biovision Hierarchy (BVH) motion capture: parser and forward kinematics.
//
// A BVH file has a HIERARCHY section (a tree of joints, each with an OFFSET
// from its parent and a list of CHANNELS in any order and any subset of
// X/Y/Z position and X/Y/Z rotation; leaves are "End Site" blocks) and a
// MOTION section ("Frames: N", "Frame Time: t", then N lines of channel
// values in hierarchy order). Units are whatever the file uses (mocap-bandai:
// centimetres, Y up); rotations are in degrees.
//
// Local transform of a joint (the usual BVH convention):
//   rotation  R = R_a1(v1) * R_a2(v2) * R_a3(v3), the rotation channels
//             multiplied in the order they are listed (e.g. "Zrotation
//             Xrotation Yrotation" gives R = Rz * Rx * Ry);
//   translation t = OFFSET, or the position channels where the joint has
//             them (see BvhPositionMode).
//   world(child) = world(parent) * [R | t].
// Nothing here is thread-hostile: a BvhMotion is a plain value.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/status.h"

namespace vidx {

enum class BvhChannel { kXposition, kYposition, kZposition, kXrotation, kYrotation, kZrotation };

// "Xposition", ..., "Zrotation".
const char* BvhChannelName(BvhChannel channel);

struct BvhJoint {
  std::string name;  // End sites are named "<parent>_End".
  int parent = -1;   // Index into BvhMotion::joints; -1 for the root.
  std::vector<int> children;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // From the parent, file units.
  std::vector<BvhChannel> channels;                  // In file order; empty for end sites.
  int first_channel = 0;                             // Column of channels[0] in a frame row.
  bool end_site = false;
};

struct BvhMotion {
  std::string source;            // Where the text came from (file path), for messages.
  std::vector<BvhJoint> joints;  // Depth-first file order; a parent precedes its children.
  int channel_count = 0;         // Values per frame row.
  double frame_time_s = 0;       // Seconds between frames (> 0).
  // frames[f] holds channel_count values; rotations in degrees.
  std::vector<std::vector<double>> frames;

  int frame_count() const { return static_cast<int>(frames.size()); }
  double fps() const { return frame_time_s > 0 ? 1.0 / frame_time_s : 0.0; }
  // Index of the joint called `name`, or -1.
  int FindJoint(const std::string& name) const;
};

// How position channels combine with the OFFSET of the joint that has them.
enum class BvhPositionMode {
  // The channels are the joint's local translation and replace OFFSET. This
  // is what mocap-bandai needs (every joint carries position channels equal to
  // its offset, and Hips's channels are its absolute position), and it is the
  // same as kAddToOffset for the common files whose root OFFSET is zero.
  kReplaceOffset,
  // translation = OFFSET + channels.
  kAddToOffset,
};

// Parses BVH text. `source` names the text in error messages, which read
// "<source>:<line>: <what is wrong>". Returns kCorrupt for malformed text
// (missing MOTION, a frame row with the wrong number of values, an unknown
// channel name, fewer frame rows than "Frames:" says, ...).
StatusOr<BvhMotion> ParseBvh(const std::string& text, const std::string& source);

// Reads and parses a BVH file; kIoError if it cannot be read.
StatusOr<BvhMotion> ReadBvhFile(const std::string& path);

// World pose of every joint at one frame, in file units and the file's world
// frame. orientations[j] maps joint j's local axes to world axes.
struct BvhPose {
  std::vector<Eigen::Vector3d> positions;
  std::vector<Eigen::Matrix3d> orientations;
};

// Forward kinematics at `frame` (VIDX_CHECK: 0 <= frame < frame_count()).
BvhPose ForwardKinematics(const BvhMotion& motion, int frame, BvhPositionMode mode = BvhPositionMode::kReplaceOffset);

// Local rotation of joint `joint` at `frame` (the rotation channels composed
// in file order; identity for a joint without rotation channels).
Eigen::Matrix3d LocalRotation(const BvhMotion& motion, int joint, int frame);

}  // namespace vidx
